# pronk: one container per component, talking DDS (ROS 2 wire format) to each other.
#
#   docker compose -f docker/compose.yaml up                      # sim + planner + learner + recorder
#   docker compose -f docker/compose.yaml --profile dashboard up  # ... plus the rclpy dashboard
#   docker compose -f docker/compose.yaml --profile hardware up hw_bridge planner learner recorder
#
# DDS-Security (docs/security.md): the hardware bridge runs secured by default (Enforce: it
# refuses to start without its enclave), so the stack that drives it must be secured too:
#   docker compose -f docker/compose.yaml --profile secure run --rm keystore   # once: keys
#   PRONK_SECURE=true docker compose -f docker/compose.yaml --profile hardware up \
#       hw_bridge planner learner recorder
# The `secure` profile's `keystore` service writes the SROS2 keystore (pronk security
# generate-artifacts with config/security/{policy,governance}.xml) into PRONK_KEYSTORE; every
# other service mounts it read-only at /keystore and uses its own enclave.
#
# Environment (from the shell or a .env file next to this file):
#   ROS_DOMAIN_ID         DDS domain of every container (default 0)
#   PRONK_LOCALHOST_ONLY  1 (default) = loopback-only Fast DDS (host network, single machine);
#                         0 = reach other hosts (then use PRONK_SECURE=true on a shared LAN)
#   PRONK_SECURE          true = DDS-Security on every service (default false; hw_bridge: true)
#   PRONK_KEYSTORE        host directory of the SROS2 keystore (default ./keystore)
#   PRONK_DATA            host directory for plans, weights and bags (default ./data)
#   CAN_IFACES            CAN interfaces of the hw_bridge (default can0)
#
# All services use the host network: DDS discovery (multicast/unicast on ports 7400+) then works
# between containers, with the host and with ROS 2 tools, with no port mapping.
# The commands follow each component's CLI (`<executable> --help`). The images carry the
# components' configs at their source paths (/src/<component>/config/...); ../config (DDS XML
# profiles) is mounted at /config, and files given there can replace them.

x-pronk: &pronk
  network_mode: host
  ipc: host            # Fast DDS shared-memory transport between containers
  restart: "no"
  environment: &pronk-env
    ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-0}"
    PRONK_LOCALHOST_ONLY: "${PRONK_LOCALHOST_ONLY:-1}"
    ROS_LOCALHOST_ONLY: "${PRONK_LOCALHOST_ONLY:-1}"         # rclpy (Humble)
    ROS_AUTOMATIC_DISCOVERY_RANGE: "${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"  # rclpy (Jazzy)
    ROS_SECURITY_ENABLE: "${PRONK_SECURE:-false}"
    ROS_SECURITY_STRATEGY: Enforce
    ROS_SECURITY_KEYSTORE: /keystore
  volumes:
    - "${PRONK_DATA:-./data}:/data"
    - "../config:/config:ro"
    - "${PRONK_KEYSTORE:-./keystore}:/keystore:ro"

services:
  sim:
    <<: *pronk
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/sim
    image: localhost/pronk/sim
    build: {context: .., dockerfile: docker/Dockerfile, target: sim}
    # the simulator's DDS node as an episode worker for the learner (/pronk/sim/episode); for the
    # real-time plant use `command: ["realtime", "--rtf", "1.0"]`. Default config (in the image):
    # /src/sim/config/default.yaml.
    entrypoint: ["/opt/pronk/bin/pronk-sim-node"]
    command: ["episode", "--service", "/pronk/sim/episode"]

  planner:
    <<: *pronk
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/planner
    image: localhost/pronk/planner
    build: {context: .., dockerfile: docker/Dockerfile, target: planner}
    # the planner's DDS node: serves /pronk/plan, solves the elastic case at start and latches it on
    # /pronk/reference (case configs in the image: /src/planner/config). The image's entrypoint
    # is the plan CLI (`pronk-plan --config ... --out ...`) for one-off solves.
    entrypoint: ["/opt/pronk/bin/pronk-planner"]
    command: ["--preload", "elastic"]

  learner:
    <<: *pronk
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/learner
    image: localhost/pronk/learner
    build: {context: .., dockerfile: docker/Dockerfile, target: learner}
    # the learner's DDS node: waits for the latched /pronk/reference, learns through the sim
    # episode worker(s), publishes /pronk/stride_result and /pronk/learning_status. The image's
    # entrypoint is the in-process CLI `pronk-learn`.
    entrypoint: ["/opt/pronk/bin/pronk-learner"]
    command: ["--out", "/data/learn", "--iterations", "150", "--workers", "/pronk/sim/episode",
              "--config", "/src/learner/config/episodic_replace.yaml"]

  recorder:
    <<: *pronk
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/monitor
    image: localhost/pronk/tools
    build: {context: .., dockerfile: docker/Dockerfile, target: tools}
    command: ["record", "-o", "/data/recording"]
    stop_signal: SIGINT          # pronk record closes the bag cleanly on SIGINT/SIGTERM
    stop_grace_period: 10s

  # Real robot: replaces the sim (start it instead of `sim`).
  hw_bridge:
    <<: *pronk
    profiles: ["hardware"]
    image: localhost/pronk/hw_bridge
    build: {context: .., dockerfile: docker/Dockerfile, target: hw_bridge}
    command: ["--config", "/src/hw_bridge/config/go1_4bus.yaml", "--backend", "socketcan"]
    # SocketCAN interfaces (can0, ...) are network devices: the host network gives access.
    cap_add: [NET_ADMIN, SYS_NICE]   # bring CAN links up, real-time scheduling
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENABLE: "${PRONK_SECURE:-true}"   # secured unless explicitly turned off
      PRONK_LOCALHOST_ONLY: "${PRONK_LOCALHOST_ONLY:-0}"  # the robot's LAN: secured
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/hw_bridge
      CAN_IFACES: "${CAN_IFACES:-can0}"
    ulimits:
      rtprio: 99
      memlock: -1

  dashboard:
    <<: *pronk
    environment:
      <<: *pronk-env
      ROS_SECURITY_ENCLAVE_OVERRIDE: /pronk/monitor
    profiles: ["dashboard"]
    image: localhost/pronk/dashboard
    build: {context: .., dockerfile: docker/Dockerfile.dashboard}
    command: ["--source", "rclpy", "--png", "/data/dashboard"]

  # One-shot: creates (or completes) the SROS2 keystore in PRONK_KEYSTORE from the shipped
  # policy; the only service that mounts it writable. Private keys stay on the host.
  keystore:
    image: localhost/pronk/tools
    build: {context: .., dockerfile: docker/Dockerfile, target: tools}
    profiles: ["secure"]
    network_mode: none
    restart: "no"
    environment:
      ROS_DOMAIN_ID: "${ROS_DOMAIN_ID:-0}"
    volumes:
      - "${PRONK_KEYSTORE:-./keystore}:/keystore"
    command: ["security", "generate-artifacts", "-k", "/keystore",
              "-p", "/src/config/security/policy.xml",
              "--governance", "/src/config/security/governance.xml"]
