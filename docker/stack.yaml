# The distributed run on a Docker Swarm: the six processes, the orchestrator and a Fast DDS Discovery Server, one
# service each, from the image docker/compose.yaml builds, on one overlay network (docker/README.md, "Across hosts
# with Docker Swarm"). docker/swarm_run.sh deploys it; by hand, on a swarm manager, from the repository's root:
#
#   docker node update --label-add neuroloco.leg.RF=yes NODE    # and RH, LF, LH: the node each leg runs on
#   NEUROLOCO_RUNS=$PWD/runs SCENARIO=scenarios/flat.yaml docker stack deploy -c docker/stack.yaml neuroloco
#   docker service ps neuroloco_orchestrator                    # until its task is Complete (or Failed)
#   docker stack rm neuroloco
#
# Discovery: an overlay network has no multicast, so the default SIMPLE discovery of docker/fastdds_profile.xml
# would find nobody. Every process is a client of the Discovery Server (the service `discovery`,
# fast-discovery-server of Debian's fastdds-tools), named by ROS_DISCOVERY_SERVER: Fast DDS 2.9 makes a
# participant that would use SIMPLE discovery a client of the servers that variable lists, resolving a name by
# DNS when the participant is made. The name is tasks.discovery, the server task's own address: through the
# service's virtual IP (the name `discovery`) no client was ever discovered (measured, docker/README.md). The
# server only introduces the participants; the data go from container to container over UDPv4 on the overlay
# network.
#
# Placement: each leg runs on the node labelled neuroloco.leg.<LEG>=yes (docker/swarm_run.sh labels the nodes
# round robin, so that with four nodes or more each leg has a host of its own, and a single node takes all four);
# the orchestrator runs on a manager, whose folder NEUROLOCO_RUNS receives the run directory.
#
# Faults: a process that dies (a SIGKILL, exit 137) is started again by Swarm in a new task after
# restart_policy.delay; one that leaves on the run's STOP (exit 0) is not. The orchestrator is never restarted.
#
# Environment: SCENARIO, ORCH_ARGS, RUN_NAME, NEUROLOCO_DOMAIN, NEUROLOCO_IMAGE, NEUROLOCO_USER,
# NEUROLOCO_CERTS and NEUROLOCO_CONTAINER_SECURITY_DIR as in docker/compose.yaml; NEUROLOCO_RUNS must be an
# absolute path here (a stack has no folder that relative paths start from).
version: "3.8"

x-process: &process
  image: ${NEUROLOCO_IMAGE:-neuroloco:latest}
  init: true
  networks: [dds]
  stop_grace_period: 5s
  environment: &environment
    NEUROLOCO_DOMAIN: ${NEUROLOCO_DOMAIN:-0}
    FASTRTPS_DEFAULT_PROFILES_FILE: /src/docker/fastdds_profile.xml
    ROS_DISCOVERY_SERVER: tasks.discovery:11811
    NEUROLOCO_SECURITY_DIR: ${NEUROLOCO_CONTAINER_SECURITY_DIR-}
  volumes:
    - ${NEUROLOCO_CERTS:?NEUROLOCO_CERTS must name a host folder (the DDS Security certificates, or an empty one)}:/certs:ro
  deploy: &deploy
    restart_policy:
      condition: on-failure
      delay: 2s

# The simulator and the legs may send through the impaired transport, as in docker/compose.yaml.
x-link-process: &link_process
  <<: *process
  environment:
    <<: *environment
    NEUROLOCO_TRANSPORT: ${NEUROLOCO_LINK_TRANSPORT:-}
    NEUROLOCO_IMPAIR: ${NEUROLOCO_IMPAIR:-}

services:
  discovery:
    image: ${NEUROLOCO_IMAGE:-neuroloco:latest}
    init: true
    networks: [dds]
    # Server 0 (its GUID prefix is derived from the id, so that the clients know it) on every interface.
    command: ["fast-discovery-server", "-i", "0", "-p", "11811"]
    deploy:
      restart_policy:
        condition: any
        delay: 1s
  simulator:
    <<: *link_process
    command: ["simulator"]
  body_reflex:
    <<: *process
    command: ["body_reflex"]
  leg_rf:
    <<: *link_process
    command: ["leg_controller", "--leg", "RF"]
    deploy:
      <<: *deploy
      placement:
        constraints: [node.labels.neuroloco.leg.RF == yes]
  leg_rh:
    <<: *link_process
    command: ["leg_controller", "--leg", "RH"]
    deploy:
      <<: *deploy
      placement:
        constraints: [node.labels.neuroloco.leg.RH == yes]
  leg_lf:
    <<: *link_process
    command: ["leg_controller", "--leg", "LF"]
    deploy:
      <<: *deploy
      placement:
        constraints: [node.labels.neuroloco.leg.LF == yes]
  leg_lh:
    <<: *link_process
    command: ["leg_controller", "--leg", "LH"]
    deploy:
      <<: *deploy
      placement:
        constraints: [node.labels.neuroloco.leg.LH == yes]
  orchestrator:
    <<: *process
    user: ${NEUROLOCO_USER:-0:0}
    environment:
      <<: *environment
      SCENARIO: ${SCENARIO:-scenarios/flat.yaml}
      ORCH_ARGS: ${ORCH_ARGS:-}
      RUN_NAME: ${RUN_NAME:-}
    volumes:
      - ${NEUROLOCO_CERTS:?NEUROLOCO_CERTS must name a host folder (the DDS Security certificates, or an empty one)}:/certs:ro
      - ${NEUROLOCO_RUNS:?NEUROLOCO_RUNS must name the absolute host folder of the run directories}:/runs
    deploy:
      restart_policy:
        condition: none
      placement:
        constraints: [node.role == manager]
    command:
      - sh
      - -c
      - |
        case "$$SCENARIO" in /*) scenario=$$SCENARIO ;; *) scenario=/src/$$SCENARIO ;; esac
        name=$${RUN_NAME:-$$(basename "$$SCENARIO" .yaml)-swarm-$$(date -u +%Y%m%d-%H%M%S)}
        eval "set -- $$ORCH_ARGS"
        exec orchestrator run "$$scenario" --attach --domain "$$NEUROLOCO_DOMAIN" --out "/runs/$$name" "$$@"

networks:
  dds:
    driver: overlay
    # No gateway bridge: the processes talk to each other only, and announce only their overlay address.
    internal: true
