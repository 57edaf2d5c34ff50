#!/usr/bin/env bash
# Makes the base image the Dockerfile builds from, without a container registry: a minimal Debian bookworm
# (`debootstrap --variant=minbase`, from the Debian mirror apt uses on this machine), imported with
# `docker import` under the tag the Dockerfile names (debian:bookworm by default, so that the same Dockerfile
# builds from the public image on a machine that has a registry).
#
#   docker/make_base_image.sh [--force] [--tag NAME:TAG]
#
# Skips when the tag already exists (--force makes the tree again and re-imports it). The root file system is
# cached as a tarball ($NEUROLOCO_CACHE, default /var/cache/neuroloco), so that when the tag is missing again
# (after `docker image rm` or a prune) the import alone takes seconds. The mirror can be forced with
# NEUROLOCO_MIRROR (and NEUROLOCO_SECURITY_MIRROR). Needs root (debootstrap) and a running Docker engine.
set -euo pipefail

tag=debian:bookworm
force=0
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1 ;;
    --tag) tag="$2"; shift ;;
    -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
    *) echo "make_base_image: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

t0=$(date +%s)
log() { echo "make_base_image [+$(($(date +%s) - t0)) s]: $*"; }

if ! docker info >/dev/null 2>&1; then
  echo "make_base_image: no Docker engine answers (docker info failed)" >&2
  exit 1
fi
if [ "$force" -eq 0 ] && docker image inspect "$tag" >/dev/null 2>&1; then
  log "$tag exists ($(docker image inspect -f '{{.Id}}' "$tag" | cut -c1-19)), nothing to do (--force makes it again)"
  exit 0
fi

cache=${NEUROLOCO_CACHE:-/var/cache/neuroloco}
tarball="$cache/debian-bookworm-minbase.tar"
mkdir -p "$cache"

# The first archive URI that apt uses for a suite (one-line sources.list entries and deb822 .sources files).
apt_uri_for() {
  local suite=$1 f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -r "$f" ] || continue
    # deb [options] URI SUITE COMPONENTS...
    awk -v s="$suite" '$1 == "deb" { i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                                     if ($(i + 1) == s) { print $i; exit } }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -r "$f" ] || continue
    # Stanzas separated by blank lines; print the first URI of a stanza whose Suites name the suite.
    awk -v s="$suite" 'function flush() { if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " s " ") && uris != "") { split(uris, u, " "); print u[1]; found = 1 }
                                          types = suites = uris = "" }
                       /^[ \t]*$/ { flush(); if (found) exit; next }
                       /^Types:/ { sub(/^Types:[ \t]*/, ""); types = $0 }
                       /^Suites:/ { sub(/^Suites:[ \t]*/, ""); suites = $0 }
                       /^URIs:/ { sub(/^URIs:[ \t]*/, ""); uris = $0 }
                       END { if (!found) flush() }' "$f"
  done
}

if [ "$force" -eq 1 ] || [ ! -s "$tarball" ]; then
  mirror=${NEUROLOCO_MIRROR:-$(apt_uri_for bookworm | head -n 1)}
  mirror=${mirror:-http://deb.debian.org/debian}
  security=${NEUROLOCO_SECURITY_MIRROR:-$(apt_uri_for bookworm-security | head -n 1)}
  security=${security:-http://deb.debian.org/debian-security}
  if ! command -v debootstrap >/dev/null 2>&1; then
    log "installing debootstrap (apt-get)"
    sudo_cmd=()
    if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends debootstrap >/dev/null
  fi
  tree=$(mktemp -d "$cache/rootfs.XXXXXX")
  trap 'rm -rf --one-file-system "$tree" "$tarball.partial"' EXIT
  log "debootstrap --variant=minbase bookworm from $mirror into $tree"
  debootstrap --variant=minbase bookworm "$tree" "$mirror" >"$cache/debootstrap.log" 2>&1 || {
    tail -n 20 "$cache/debootstrap.log" >&2
    echo "make_base_image: debootstrap failed (log: $cache/debootstrap.log)" >&2
    exit 1
  }
  log "debootstrap done; making it look like the public image (apt sources with updates and security, apt clean)"
  # The public debian:bookworm image's sources (deb822), on this machine's mirror.
  rm -f "$tree/etc/apt/sources.list"
  cat >"$tree/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
  # As in the public image: no services started by package scripts, no downloaded .debs or translations kept.
  printf '#!/bin/sh\nexit 101\n' >"$tree/usr/sbin/policy-rc.d"
  chmod 755 "$tree/usr/sbin/policy-rc.d"
  cat >"$tree/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
  echo 'Acquire::Languages "none";' >"$tree/etc/apt/apt.conf.d/docker-no-languages"
  # dpkg without fsync: a layer is written once and committed whole (the public image does the same).
  echo 'force-unsafe-io' >"$tree/etc/dpkg/dpkg.cfg.d/docker-apt-speedup"
  rm -rf "$tree"/var/lib/apt/lists/* "$tree"/var/cache/apt/*.bin "$tree"/var/cache/apt/archives/*.deb \
         "$tree"/var/log/*.log "$tree"/tmp/* "$tree"/etc/hostname
  : >"$tree/etc/resolv.conf"  # docker provides its own
  log "packing the tree ($(du -sh "$tree" | cut -f1)) into $tarball"
  # /dev, /proc and /sys are provided by the container runtime: only the empty folders go in.
  tar --numeric-owner --xattrs -C "$tree" --exclude='./dev/*' --exclude='./proc/*' --exclude='./sys/*' \
      -cf "$tarball.partial" .
  mv "$tarball.partial" "$tarball"
  rm -rf "$tree"
  trap - EXIT
else
  log "using the cached root file system $tarball ($(du -h "$tarball" | cut -f1))"
fi

log "docker import $tarball as $tag"
docker import \
  --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
  --change 'CMD ["bash"]' \
  --change 'LABEL org.neuroloco.base="debootstrap --variant=minbase bookworm (docker/make_base_image.sh)"' \
  --message "debootstrap --variant=minbase bookworm (docker/make_base_image.sh)" \
  "$tarball" "$tag" >/dev/null
log "done: $tag is $(docker image inspect -f '{{.Size}}' "$tag" | awk '{ printf "%.0f MB", $1 / 1e6 }'), made in $(($(date +%s) - t0)) s"
