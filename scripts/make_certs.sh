#!/usr/bin/env bash
# The certificates and signed documents of DDS Security (docs/security.md), made with the OpenSSL command line:
#
#   scripts/make_certs.sh [DIR]          (default: build/security of the repository)
#
# DIR gets a local certificate authority (ca.pem, ca.key), one identity per process (<name>.pem, <name>.key:
# ECDSA P-256, signed by the CA; the subject is /O=neuroloco/CN=<name>), the governance document signed by the CA
# (governance.p7s, from security/governance.xml) and each process's permissions signed by the CA
# (permissions_<name>.p7s, from security/permissions.xml.in and its line of security/grants.txt). The processes
# are the names of security/grants.txt, with {L} read as each leg of common/include/common/legs.hpp.
#
# Idempotent: what exists and is still right is kept (a second call changes nothing and takes a fraction of a
# second); a missing or changed piece is made again, and a new CA makes everything again. Calls at the same time
# are serialised by a lock on DIR/.lock. Private keys are readable by their owner only.
set -euo pipefail
repo_dir=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$repo_dir/build/security}
templates=$repo_dir/security
openssl=${OPENSSL:-openssl}
command -v "$openssl" >/dev/null || { echo "make_certs.sh: '$openssl' is not installed (Debian package openssl; scripts/setup.sh)" >&2; exit 2; }
for f in governance.xml permissions.xml.in grants.txt; do
  [ -r "$templates/$f" ] || { echo "make_certs.sh: cannot read $templates/$f" >&2; exit 2; }
done
[ -r "$repo_dir/common/include/common/legs.hpp" ] || { echo "make_certs.sh: cannot read common/include/common/legs.hpp" >&2; exit 2; }

mkdir -p "$dir"
exec 9>>"$dir/.lock"
flock 9

# The legs, from the code's own list: constexpr std::array<const char*, kLegCount> kLegNames{"RF", "RH", "LF", "LH"};
legs=$(sed -n 's/.*kLegNames{\([^}]*\)}.*/\1/p' "$repo_dir/common/include/common/legs.hpp" | tr -d '" ' | tr ',' ' ')
[ -n "$legs" ] || { echo "make_certs.sh: no kLegNames in common/include/common/legs.hpp" >&2; exit 2; }

# grants.txt's lines, each leg's line made out of a {L} line: "name publish subscribe", topics comma-separated.
grants() {
  local name pub sub L
  while read -r name pub sub; do
    case "$name" in ''|'#'*) continue ;; esac
    if [[ $name == *'{L}'* ]]; then
      for L in $legs; do echo "${name//\{L\}/$L} ${pub//\{L\}/$L} ${sub//\{L\}/$L}"; done
    else
      echo "$name $(expand_legs "$pub") $(expand_legs "$sub")"
    fi
  done <"$templates/grants.txt"
}
# A topic list with every {L} topic repeated for each leg.
expand_legs() {
  local out="" t L
  IFS=, read -ra ts <<<"$1"
  for t in "${ts[@]}"; do
    if [[ $t == *'{L}'* ]]; then
      for L in $legs; do out+="${out:+,}${t//\{L\}/$L}"; done
    else
      out+="${out:+,}$t"
    fi
  done
  echo "$out"
}
# <topic> lines of a comma-separated list.
topic_lines() {
  local t
  IFS=, read -ra ts <<<"$1"
  for t in "${ts[@]}"; do printf '            <topic>%s</topic>\n' "$t"; done
}

changed=0
fresh_ca=0
umask 077
if [ ! -s "$dir/ca.pem" ] || [ ! -s "$dir/ca.key" ]; then
  "$openssl" ecparam -name prime256v1 -genkey -noout -out "$dir/ca.key.tmp"
  "$openssl" req -new -x509 -sha256 -days 36500 -key "$dir/ca.key.tmp" -subj "/O=neuroloco/CN=neuroloco CA" \
    -out "$dir/ca.pem.tmp" 2>/dev/null
  mv "$dir/ca.key.tmp" "$dir/ca.key"
  mv "$dir/ca.pem.tmp" "$dir/ca.pem"
  chmod 644 "$dir/ca.pem"
  fresh_ca=1
  changed=1
fi

# The identities this CA signed, checked in one call: "<dir>/<name>.pem: OK" for each good one.
names=$(grants | awk '{ print $1 }')
verified=""
if [ "$fresh_ca" = 0 ]; then
  existing=()
  for name in $names; do [ -s "$dir/$name.pem" ] && existing+=("$dir/$name.pem"); done
  [ ${#existing[@]} -eq 0 ] || verified=$("$openssl" verify -CAfile "$dir/ca.pem" "${existing[@]}" 2>/dev/null || true)
fi

# Each process: its identity (made again if missing or not signed by this CA) and its permissions document
# (signed again if its text changed or the CA is new).
while read -r name pub sub; do
  if [ "$fresh_ca" = 1 ] || [ ! -s "$dir/$name.pem" ] || [ ! -s "$dir/$name.key" ] ||
     ! grep -qxF "$dir/$name.pem: OK" <<<"$verified"; then
    "$openssl" ecparam -name prime256v1 -genkey -noout -out "$dir/$name.key.tmp"
    "$openssl" req -new -sha256 -key "$dir/$name.key.tmp" -subj "/O=neuroloco/CN=$name" -out "$dir/$name.csr"
    "$openssl" x509 -req -sha256 -days 36500 -in "$dir/$name.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
      -CAcreateserial -out "$dir/$name.pem.tmp" 2>/dev/null
    rm -f "$dir/$name.csr"
    mv "$dir/$name.key.tmp" "$dir/$name.key"
    mv "$dir/$name.pem.tmp" "$dir/$name.pem"
    chmod 644 "$dir/$name.pem"
    changed=1
  fi
  xml=$(sed -e "s|@NAME@|$name|" -e "s|@SUBJECT@|CN=$name,O=neuroloco|" "$templates/permissions.xml.in" |
        awk -v publish="$(topic_lines "$pub")" -v subscribe="$(topic_lines "$sub")" \
            '$0 == "@PUBLISH@" { print publish; next } $0 == "@SUBSCRIBE@" { print subscribe; next } { print }')
  if [ "$fresh_ca" = 1 ] || [ ! -s "$dir/permissions_$name.p7s" ] || [ ! -f "$dir/permissions_$name.xml" ] ||
     [ "$xml" != "$(cat "$dir/permissions_$name.xml")" ]; then
    printf '%s\n' "$xml" >"$dir/permissions_$name.xml.tmp"
    "$openssl" smime -sign -in "$dir/permissions_$name.xml.tmp" -text -out "$dir/permissions_$name.p7s.tmp" \
      -signer "$dir/ca.pem" -inkey "$dir/ca.key"
    mv "$dir/permissions_$name.xml.tmp" "$dir/permissions_$name.xml"
    mv "$dir/permissions_$name.p7s.tmp" "$dir/permissions_$name.p7s"
    chmod 644 "$dir/permissions_$name.xml" "$dir/permissions_$name.p7s"
    changed=1
  fi
done < <(grants)

if [ "$fresh_ca" = 1 ] || [ ! -s "$dir/governance.p7s" ] || ! cmp -s "$templates/governance.xml" "$dir/governance.xml"; then
  "$openssl" smime -sign -in "$templates/governance.xml" -text -out "$dir/governance.p7s.tmp" \
    -signer "$dir/ca.pem" -inkey "$dir/ca.key"
  cp "$templates/governance.xml" "$dir/governance.xml"
  mv "$dir/governance.p7s.tmp" "$dir/governance.p7s"
  chmod 644 "$dir/governance.xml" "$dir/governance.p7s"
  changed=1
fi

if [ "$changed" = 1 ]; then echo "make_certs.sh: certificates and signed documents made in $dir"; fi
