# CoMuRoS on Docker Compose: the hardware_experiment system, one service per
# executable and, per robot, one agent and one driver.
#
#   docker-compose -f deploy/compose.yaml up --build      # in containers (deploy/Dockerfile)
#   comuros launch deploy/compose.yaml                    # the same services as local processes
#
# Configuration comes from the environment (or deploy/.env, which both read),
# always with ${VAR:-default}: COMUROS_DOMAIN, COMUROS_PARTITION, COMUROS_SCENARIO,
# COMUROS_LOG_LEVEL, COMUROS_STATE_DIR, COMUROS_CHAT_PORT, ... (docs/deployment.md).
# Keys without a value (`OPENAI_API_KEY:`) are passed through from the caller's
# environment when set there: API keys never appear in this file. The chat's
# access token is a mounted secret file (service chat-public).
#
# Every container uses the host's network: DDS discovery (multicast, or the
# unicast / discovery-server profiles in deploy/dds/) then reaches robots on
# other machines exactly as local processes do.

x-comuros-service: &comuros-service
  image: comuros:${COMUROS_IMAGE_TAG:-latest}
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  network_mode: host
  init: true
  restart: on-failure
  stop_grace_period: 10s
  volumes:
    - ../scenarios:/opt/comuros/scenarios:ro
    - ../robots/types:/opt/comuros/robots/types:ro
    - ../deploy:/opt/comuros/deploy:ro
    - comuros-state:/tmp/comuros-state

# The DDS settings every process shares. A key without a value is passed
# through from the caller's environment if set there (and left unset otherwise).
x-comuros-environment: &comuros-environment
  COMUROS_DOMAIN: ${COMUROS_DOMAIN:-0}
  COMUROS_PARTITION: ${COMUROS_PARTITION:-}
  COMUROS_LOG_LEVEL: ${COMUROS_LOG_LEVEL:-warn}
  COMUROS_TIME_SCALE:
  COMUROS_INTERFACE:
  COMUROS_PEERS:
  COMUROS_SHM:
  FASTRTPS_DEFAULT_PROFILES_FILE:

services:
  world-sim:
    <<: *comuros-service
    # Like the journal, the world's snapshot outlives restarts (a restarted
    # world continues where it was); one per partition.
    command:
      - comuros-world-sim
      - --scenario
      - ${COMUROS_SCENARIO:-hardware_experiment}
      - --snapshot
      - ${COMUROS_STATE_DIR:-/tmp/comuros-state}/world-${COMUROS_PARTITION:-default}.snapshot
    environment: *comuros-environment

  llm-gateway:
    <<: *comuros-service
    command: ["comuros-llm-gateway"]
    environment:
      <<: *comuros-environment
      # Only the variables deploy/llm.json names; their values stay in the caller's environment.
      OPENAI_API_KEY:
      XAI_API_KEY:
      DEEPSEEK_API_KEY:

  event-classifier:
    <<: *comuros-service
    command: ["comuros-event-classifier", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}"]
    environment: *comuros-environment
    depends_on: [llm-gateway]

  task-manager:
    <<: *comuros-service
    # The journal outlives restarts (restart: on-failure resumes the mission
    # from it); a new partition starts a new journal, hence the name.
    command:
      - comuros-task-manager
      - --scenario
      - ${COMUROS_SCENARIO:-hardware_experiment}
      - --journal
      - ${COMUROS_STATE_DIR:-/tmp/comuros-state}/task-manager-${COMUROS_PARTITION:-default}.journal
      - --watchdog
      - ${COMUROS_WATCHDOG_S:-60}
    environment: *comuros-environment
    depends_on: [llm-gateway, event-classifier, world-sim]

  chat:
    <<: *comuros-service
    command: ["comuros-chat", "--bind", "127.0.0.1", "--port", "${COMUROS_CHAT_PORT:-8765}"]
    environment: *comuros-environment
    depends_on: [task-manager]

  # The web interface for other machines: binds every address and requires the
  # token in the secret file (Docker mounts it at /run/secrets/chat_token; for
  # `comuros launch`, COMUROS_SECRETS_DIR names a directory holding chat_token).
  # Not started unless asked: COMPOSE_PROFILES=public, or --only chat-public.
  chat-public:
    <<: *comuros-service
    profiles: [public]
    command:
      - comuros-chat
      - --bind
      - 0.0.0.0
      - --port
      - ${COMUROS_PUBLIC_CHAT_PORT:-8766}
      - --token-file
      - ${COMUROS_SECRETS_DIR:-/run/secrets}/chat_token
    environment: *comuros-environment
    secrets: [chat_token]
    depends_on: [task-manager]

  # Per robot: the simulated driver (replace it by the robot's real driver on
  # the robot itself) and the agent that runs the robot's programs.
  driver-robot_dog:
    <<: *comuros-service
    command: ["comuros-driver-sim", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "robot_dog"]
    environment: *comuros-environment
    depends_on: [world-sim]
  agent-robot_dog:
    <<: *comuros-service
    command: ["comuros-robot-agent", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "robot_dog"]
    environment: *comuros-environment
    depends_on: [driver-robot_dog, llm-gateway]

  driver-waffle:
    <<: *comuros-service
    command: ["comuros-driver-sim", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "waffle"]
    environment: *comuros-environment
    depends_on: [world-sim]
  agent-waffle:
    <<: *comuros-service
    command: ["comuros-robot-agent", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "waffle"]
    environment: *comuros-environment
    depends_on: [driver-waffle, llm-gateway]

  driver-burger:
    <<: *comuros-service
    command: ["comuros-driver-sim", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "burger"]
    environment: *comuros-environment
    depends_on: [world-sim]
  agent-burger:
    <<: *comuros-service
    command: ["comuros-robot-agent", "--scenario", "${COMUROS_SCENARIO:-hardware_experiment}", "--robot", "burger"]
    environment: *comuros-environment
    depends_on: [driver-burger, llm-gateway]

volumes:
  comuros-state: {}

secrets:
  chat_token:
    file: ${COMUROS_CHAT_TOKEN_FILE:-./secrets/chat_token}
