# The distributed run in containers: the six processes and the orchestrator, one container each, all from one
# image, on one bridge network (docker/README.md has the how and the why). From the repository's root:
#
#   docker-compose -f docker/compose.yaml build
#   SCENARIO=scenarios/flat.yaml docker-compose -f docker/compose.yaml \
#       up --abort-on-container-exit --exit-code-from orchestrator orchestrator
#   docker-compose -f docker/compose.yaml down
#
# Naming the orchestrator service makes compose start the six others (depends_on) but attach to, and stop on, the
# orchestrator alone: a leg killed by docker/fault.sh, or a process that leaves on STOP a moment before the
# orchestrator has written its figures, must not end the run.
#
# Environment (all optional):
#   SCENARIO          scenario file, relative to the source folder /src (default scenarios/flat.yaml)
#   ORCH_ARGS         more arguments for `orchestrator run`, as shell words: "--set duration=6 --set seed=2"
#   RUN_NAME          the run directory's name under the runs folder (default <scenario>-compose-<UTC time>)
#   NEUROLOCO_RUNS    the host folder the run directories land in (default ../runs: runs/ of the repository)
#   NEUROLOCO_DOMAIN  DDS domain id (default 0; each compose project has a network of its own)
#   NEUROLOCO_IMAGE   image tag (default neuroloco:latest); BASE_IMAGE the image it builds FROM (debian:bookworm)
#   NEUROLOCO_USER    uid:gid the orchestrator writes the run directory as (default 0:0)
#   NEUROLOCO_IMPAIR  impaired links, as the scenario key impair ("delay_ms=5,loss=0.01,seed=1"), with
#   NEUROLOCO_LINK_TRANSPORT=impaired: the simulator and the four legs send through the impaired UDPv4 transport
#                     (docs/distributed.md); docker/compose_run.sh sets both from the scenario's impair or --set impair=
#   NEUROLOCO_CERTS   the host folder of the DDS Security certificates (default ../build/security, which
#                     docker/compose_run.sh makes with scripts/make_certs.sh), mounted read-only at /certs in every
#                     container; each process takes its own identity from it (docs/security.md)
#   NEUROLOCO_CONTAINER_SECURITY_DIR  the folder the processes are given (default /certs); empty: not secured
#                     (docker/compose_run.sh empties it with --set security.enabled=false)
#   NEUROLOCO_CONTAINER_DISCOVERY  how the processes discover one another (default: unicast to the services by
#                     name, peers:simulator,...,orchestrator; empty: Fast DDS's multicast discovery)
# Works with docker-compose 1.29 (the unversioned Compose Specification) and with `docker compose` v2.

x-process: &process
  image: ${NEUROLOCO_IMAGE:-neuroloco:latest}
  init: true                      # a small init as PID 1: signals and children handled as on a host
  networks: [dds]
  stop_grace_period: 5s           # SIGTERM is a clean exit within 2 s; SIGKILL after 5 s
  environment: &environment
    NEUROLOCO_DOMAIN: ${NEUROLOCO_DOMAIN:-0}
    # UDPv4 only (no shared memory between containers): see the file.
    FASTRTPS_DEFAULT_PROFILES_FILE: /src/docker/fastdds_profile.xml
    # Discovery by unicast alone, to the other services by name (common/include/common/dds.hpp, Discovery): no
    # multicast, which with DDS Security in Fast DDS 2.9.1 left some participants never authenticated
    # (docs/security.md, "Limits"). Empty: Fast DDS's default SIMPLE discovery by multicast.
    NEUROLOCO_DISCOVERY: ${NEUROLOCO_CONTAINER_DISCOVERY-peers:simulator,body_reflex,leg_rf,leg_rh,leg_lf,leg_lh,orchestrator}
    # DDS Security: every process is secured with the identity of its name from the read-only certificate folder.
    NEUROLOCO_SECURITY_DIR: ${NEUROLOCO_CONTAINER_SECURITY_DIR-/certs}
  volumes:
    - ${NEUROLOCO_CERTS:-../build/security}:/certs:ro

# Both ends of every leg's link, the simulator and the legs, may send through the impaired transport (as a
# native run with the scenario key impair does); the body reflex and the orchestrator never do. Empty: the
# profile's transport.
x-link-process: &link_process
  <<: *process
  environment:
    <<: *environment
    NEUROLOCO_TRANSPORT: ${NEUROLOCO_LINK_TRANSPORT:-}
    NEUROLOCO_IMPAIR: ${NEUROLOCO_IMPAIR:-}

services:
  simulator:
    <<: *link_process
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE_IMAGE: ${BASE_IMAGE:-debian:bookworm}
    command: ["simulator"]
  body_reflex:
    <<: *process
    command: ["body_reflex"]
  leg_rf:
    <<: *link_process
    command: ["leg_controller", "--leg", "RF"]
  leg_rh:
    <<: *link_process
    command: ["leg_controller", "--leg", "RH"]
  leg_lf:
    <<: *link_process
    command: ["leg_controller", "--leg", "LF"]
  leg_lh:
    <<: *link_process
    command: ["leg_controller", "--leg", "LH"]
  orchestrator:
    <<: *process
    depends_on: [simulator, body_reflex, leg_rf, leg_rh, leg_lf, leg_lh]
    user: ${NEUROLOCO_USER:-0:0}
    environment:
      <<: *environment
      SCENARIO: ${SCENARIO:-scenarios/flat.yaml}
      ORCH_ARGS: ${ORCH_ARGS:-}
      RUN_NAME: ${RUN_NAME:-}
    volumes:
      - ${NEUROLOCO_CERTS:-../build/security}:/certs:ro
      - ${NEUROLOCO_RUNS:-../runs}:/runs
    # --attach: the processes are the other services, not children. The run's name defaults to the scenario's
    # file name and the UTC time; ORCH_ARGS is read as shell words (quote a value that has spaces).
    command:
      - sh
      - -c
      - |
        case "$$SCENARIO" in /*) scenario=$$SCENARIO ;; *) scenario=/src/$$SCENARIO ;; esac
        name=$${RUN_NAME:-$$(basename "$$SCENARIO" .yaml)-compose-$$(date -u +%Y%m%d-%H%M%S)}
        eval "set -- $$ORCH_ARGS"
        exec orchestrator run "$$scenario" --attach --domain "$$NEUROLOCO_DOMAIN" --out "/runs/$$name" "$$@"

networks:
  dds:
    driver: bridge
