// Reading compose files: the fields comuros launch uses, YAML merge keys, the
// variable sources, and errors that name file, line, service and field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>

#include "comuros/launch/compose.h"

namespace comuros::launch {
namespace {

namespace fs = std::filesystem;

Expected<ComposeProject> parse(const std::string& text, std::map<std::string, std::string> variables = {}) {
  return parse_compose(text, "test.yaml", fs::temp_directory_path(), Variables::fixed(std::move(variables)));
}

std::string error_of(const std::string& text) {
  auto project = parse(text);
  return project ? std::string("(no error)") : project.error().message;
}

TEST(Compose, ReadsTheFieldsLaunchUses) {
  auto project = parse(R"(
services:
  a:
    image: ignored:latest
    volumes: [../x:/x]
    command: ["prog", "--name", "${NAME:-anon}"]
    environment:
      PLAIN: "1"
      NUMBER: 7
    restart: on-failure:4
    stop_grace_period: 1m30s
    stop_signal: SIGINT
  b:
    entrypoint: /bin/sh -c
    command: "'echo hi'"
    environment: ["X=1", "Y=a=b"]
    depends_on:
      a: {condition: service_healthy}
    restart: "no"
    profiles: [extra]
)", {{"NAME", "world"}});
  ASSERT_TRUE(project) << project.error().message;
  ASSERT_EQ(project->services.size(), 2u);
  const ServiceSpec& a = project->services[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.line, 3);
  EXPECT_EQ(a.command, (std::vector<std::string>{"prog", "--name", "world"}));
  EXPECT_EQ(a.environment, (std::map<std::string, std::string>{{"PLAIN", "1"}, {"NUMBER", "7"}}));
  EXPECT_EQ(a.restart.mode, RestartMode::kOnFailure);
  EXPECT_EQ(a.restart.max_retries, 4);
  EXPECT_EQ(a.stop_grace_period, std::chrono::milliseconds(90000));
  EXPECT_EQ(a.stop_signal, SIGINT);
  const ServiceSpec& b = *project->find("b");
  EXPECT_EQ(b.command, (std::vector<std::string>{"/bin/sh", "-c", "echo hi"})) << "entrypoint + command";
  EXPECT_EQ(b.environment.at("Y"), "a=b");
  ASSERT_EQ(b.depends_on.size(), 1u);
  EXPECT_EQ(b.depends_on[0].service, "a");
  EXPECT_EQ(b.depends_on[0].condition, DependCondition::kHealthy);
  EXPECT_EQ(b.restart.mode, RestartMode::kNo);
  EXPECT_EQ(b.profiles, (std::vector<std::string>{"extra"}));
}

TEST(Compose, MergeKeysInServicesAndEnvironments) {
  auto project = parse(R"(
x-base: &base
  restart: always
  command: ["base"]
x-env: &env
  SHARED: "from-anchor"
  OVERRIDDEN: "anchor"
services:
  a:
    <<: *base
    command: ["own"]
    environment:
      <<: *env
      OVERRIDDEN: "own"
  b:
    <<: *base
    environment: *env
)");
  ASSERT_TRUE(project) << project.error().message;
  const ServiceSpec& a = *project->find("a");
  EXPECT_EQ(a.command, (std::vector<std::string>{"own"})) << "a key written in the map wins over the merged one";
  EXPECT_EQ(a.restart.mode, RestartMode::kAlways);
  EXPECT_EQ(a.environment.at("SHARED"), "from-anchor");
  EXPECT_EQ(a.environment.at("OVERRIDDEN"), "own");
  EXPECT_EQ(project->find("b")->command, (std::vector<std::string>{"base"}));
}

TEST(Compose, KeysWithoutValuesPassTheCallersValueThrough) {
  const std::string text = R"(
services:
  gateway:
    command: [gw]
    environment:
      OPENAI_API_KEY:
  listed:
    command: [gw]
    environment: [XAI_API_KEY]
)";
  auto without = parse(text);
  ASSERT_TRUE(without) << without.error().message;
  EXPECT_EQ(without->find("gateway")->environment.count("OPENAI_API_KEY"), 0u) << "unset stays unset";
  EXPECT_EQ(without->find("listed")->environment.count("XAI_API_KEY"), 0u);
  auto with = parse(text, {{"OPENAI_API_KEY", "sk-test"}, {"XAI_API_KEY", "xai-test"}});
  ASSERT_TRUE(with) << with.error().message;
  EXPECT_EQ(with->find("gateway")->environment.at("OPENAI_API_KEY"), "sk-test");
  EXPECT_EQ(with->find("listed")->environment.at("XAI_API_KEY"), "xai-test");
}

TEST(Compose, DependsOnListForm) {
  auto project = parse("services:\n  a: {command: [a]}\n  b: {command: [b], depends_on: [a]}\n");
  ASSERT_TRUE(project) << project.error().message;
  ASSERT_EQ(project->find("b")->depends_on.size(), 1u);
  EXPECT_EQ(project->find("b")->depends_on[0].condition, DependCondition::kStarted);
}

TEST(Compose, ErrorsNameFileLineServiceAndField) {
  EXPECT_EQ(error_of("services:\n  a:\n    command: [a]\n    restrat: always\n")
                .rfind("test.yaml:4: services.a.restrat: unknown field", 0), 0u)
      << error_of("services:\n  a:\n    command: [a]\n    restrat: always\n");
  const std::string restart = error_of("services:\n  a:\n    command: [a]\n    restart: sometimes\n");
  EXPECT_EQ(restart.rfind("test.yaml:4: services.a.restart: 'sometimes' is not a restart policy", 0), 0u) << restart;
  EXPECT_NE(restart.find("unless-stopped"), std::string::npos) << "the message lists what is allowed";
  const std::string dependency = error_of("services:\n  a:\n    command: [a]\n    depends_on: [nobody]\n");
  EXPECT_NE(dependency.find("services.a.depends_on: 'nobody' is not a service of this file (services: a)"),
            std::string::npos) << dependency;
  const std::string no_command = error_of("services:\n  a:\n    image: x\n");
  EXPECT_EQ(no_command.rfind("test.yaml:2: services.a: no command", 0), 0u) << no_command;
  const std::string boolean = error_of("services:\n  a:\n    command: [a]\n    environment:\n      DEBUG: yes\n");
  EXPECT_NE(boolean.find("services.a.environment.DEBUG: 'yes' is a YAML boolean; quote it"), std::string::npos) << boolean;
  const std::string grace = error_of("services:\n  a:\n    command: [a]\n    stop_grace_period: soon\n");
  EXPECT_NE(grace.find("services.a.stop_grace_period: 'soon' is not a duration"), std::string::npos) << grace;
  const std::string variable = error_of("services:\n  a:\n    command: [\"${ROBOT:?which robot}\"]\n");
  EXPECT_NE(variable.find("services.a.command[0]: required variable ROBOT is not set: which robot"), std::string::npos)
      << variable;
  const std::string yaml = error_of("services:\n  a: [unclosed\n");
  EXPECT_NE(yaml.find("test.yaml:"), std::string::npos);
  EXPECT_NE(yaml.find("not valid YAML"), std::string::npos) << yaml;
  EXPECT_NE(error_of("servces:\n  a: {command: [a]}\n").find("servces: unknown top-level field"), std::string::npos);
  EXPECT_NE(error_of("services: {}\n").find("services: expected a map of at least one service"), std::string::npos);
  EXPECT_NE(error_of("services:\n  a: {command: [a], depends_on: {a: {condition: service_started}}}\n")
                .find("cannot depend on itself"), std::string::npos);
  EXPECT_NE(error_of("services:\n  a: {command: [a], depends_on: {b: {condition: when_ready}}}\n  b: {command: [b]}\n")
                .find("'when_ready': use service_started"), std::string::npos);
}

TEST(Compose, DependencyCyclesAreNamed) {
  const std::string cycle = error_of(
      "services:\n  a: {command: [a], depends_on: [b]}\n  b: {command: [b], depends_on: [c]}\n  c: {command: [c], depends_on: [a]}\n");
  EXPECT_NE(cycle.find("dependency cycle: a -> b -> c -> a"), std::string::npos) << cycle;
}

class ComposeFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("comuros-compose-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    unsetenv("COMUROS_TEST_FROM_SHELL");
    fs::remove_all(dir_);
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

TEST_F(ComposeFile, DotEnvBesideTheFileThenTheShellThenOverrides) {
  write("compose.yaml", "services:\n  a:\n    command: [\"${A:-none}\", \"${B:-none}\", \"${C:-none}\"]\n"
                        "    env_file: extra.env\n    environment: {FROM_ENV_FILE_OVERRIDDEN: own}\n");
  write(".env", "A=dotenv\nB=dotenv\nC=dotenv\n");
  write("extra.env", "FROM_ENV_FILE=1\nFROM_ENV_FILE_OVERRIDDEN=file\n");
  setenv("B", "shell", 1);
  setenv("C", "shell", 1);
  auto variables = Variables::for_compose_file(dir_ / "compose.yaml", {{"C", "override"}});
  ASSERT_TRUE(variables) << variables.error().message;
  auto project = load_compose(dir_ / "compose.yaml", *variables);
  unsetenv("B");
  unsetenv("C");
  ASSERT_TRUE(project) << project.error().message;
  const ServiceSpec& a = project->services.at(0);
  EXPECT_EQ(a.command, (std::vector<std::string>{"dotenv", "shell", "override"}));
  EXPECT_EQ(a.environment.at("FROM_ENV_FILE"), "1");
  EXPECT_EQ(a.environment.at("FROM_ENV_FILE_OVERRIDDEN"), "own") << "environment wins over env_file";
  EXPECT_EQ(a.environment.count("A"), 0u) << ".env only feeds interpolation, like docker-compose";
}

TEST_F(ComposeFile, MissingFilesAreClearErrors) {
  auto project = load_compose(dir_ / "nowhere.yaml", Variables::fixed({}));
  ASSERT_FALSE(project);
  EXPECT_NE(project.error().message.find("nowhere.yaml: cannot read the compose file"), std::string::npos);
  write("compose.yaml", "services:\n  a:\n    command: [a]\n    env_file: missing.env\n");
  auto env_file = load_compose(dir_ / "compose.yaml", Variables::fixed({}));
  ASSERT_FALSE(env_file);
  EXPECT_NE(env_file.error().message.find("services.a.env_file: "), std::string::npos) << env_file.error().message;
  EXPECT_NE(env_file.error().message.find("missing.env: no such file"), std::string::npos) << env_file.error().message;
}

}  // namespace
}  // namespace comuros::launch
