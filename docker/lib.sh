# Shared by docker/compose_run.sh, docker/fault.sh and tests/docker/test_compose.sh (sourced, not run).
# shellcheck shell=bash

docker_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo_dir=$(dirname "$docker_dir")
compose_file="$docker_dir/compose.yaml"

# The compose project: COMPOSE_PROJECT_NAME, else compose's own default for this file (its folder's name).
project=${COMPOSE_PROJECT_NAME:-docker}

# The compose command: docker-compose (Debian's 1.29) where it is installed, else the `docker compose` plugin.
compose_cmd=()
if command -v docker-compose >/dev/null 2>&1; then
  compose_cmd=(docker-compose)
elif docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
fi

compose() {
  if [ ${#compose_cmd[@]} -eq 0 ]; then
    echo "neither docker-compose nor the docker compose plugin is installed" >&2
    return 127
  fi
  "${compose_cmd[@]}" -f "$compose_file" -p "$project" "$@"
}

# The container of a service of the project (running or not), by the labels both compose versions set.
container_of() {
  docker ps -aq --filter "label=com.docker.compose.project=$project" --filter "label=com.docker.compose.service=$1" |
    head -n 1
}
# The project's running containers.
running_containers() { docker ps -q --filter "label=com.docker.compose.project=$project"; }

# The host folder of the run directories, as compose.yaml mounts it: NEUROLOCO_RUNS (a relative path is
# relative to docker/, as compose reads it), else the repository's runs/.
runs_dir() {
  local d=${NEUROLOCO_RUNS:-../runs}
  case "$d" in /*) ;; *) d="$docker_dir/$d" ;; esac
  mkdir -p "$d"
  (cd "$d" && pwd)
}

# Process names (events.csv, run/status) to compose services and back: leg_RF <-> leg_rf.
service_of() {
  case "$1" in
    simulator|body_reflex) echo "$1" ;;
    leg_RF|leg_RH|leg_LF|leg_LH) echo "${1,,}" ;;
    RF|RH|LF|LH) echo "leg_${1,,}" ;;
    leg_rf|leg_rh|leg_lf|leg_lh) echo "$1" ;;
    *) return 1 ;;
  esac
}
process_of() {
  case "$1" in
    leg_rf|leg_rh|leg_lf|leg_lh) echo "leg_${1#leg_}" | sed 's/_\(..\)$/_\U\1/' ;;
    *) echo "$1" ;;
  esac
}

# Seconds since the epoch with a fraction, for elapsed times.
now_s() { date +%s.%N; }
elapsed_since() { awk -v a="$1" -v b="$(now_s)" 'BEGIN { printf "%.1f", b - a }'; }
