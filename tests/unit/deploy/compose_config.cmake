# Runs `docker-compose -f COMPOSE_FILE config` and fails when docker-compose
# rejects the file, or when the rendered configuration lacks a service or
# holds a secret value. cmake -DCOMPOSE_FILE=... -P compose_config.cmake
find_program(DOCKER_COMPOSE docker-compose)
if(NOT DOCKER_COMPOSE)
  message(FATAL_ERROR "docker-compose is not installed (package docker-compose; bash deploy/setup.sh installs it)")
endif()
# Defaults only: the caller's COMUROS_* settings must not change what is checked.
foreach(variable COMUROS_DOMAIN COMUROS_PARTITION COMUROS_SCENARIO COMUROS_STATE_DIR OPENAI_API_KEY XAI_API_KEY DEEPSEEK_API_KEY)
  unset(ENV{${variable}})
endforeach()
execute_process(COMMAND ${DOCKER_COMPOSE} -f ${COMPOSE_FILE} config
                RESULT_VARIABLE result OUTPUT_VARIABLE rendered ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "docker-compose config rejects ${COMPOSE_FILE}:\n${errors}")
endif()
foreach(service world-sim llm-gateway event-classifier task-manager chat
                driver-robot_dog agent-robot_dog driver-waffle agent-waffle driver-burger agent-burger)
  string(FIND "${rendered}" "\n  ${service}:\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "docker-compose config: no service ${service} in ${COMPOSE_FILE}:\n${rendered}")
  endif()
endforeach()
# API keys are passed through from the environment, never written in the file.
foreach(key OPENAI_API_KEY XAI_API_KEY DEEPSEEK_API_KEY)
  string(FIND "${rendered}" "${key}: null" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "docker-compose config: ${key} must be a pass-through (`${key}:` without a value):\n${rendered}")
  endif()
endforeach()
message(STATUS "docker-compose config accepts ${COMPOSE_FILE}")
