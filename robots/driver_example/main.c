/*
 * comuros-driver-example --robot NAME [--x X --y Y] [--speed MPS]
 *
 * A complete CoMuRoS driver in one file, written on Cyclone DDS's C API and the
 * types idlc generates from idl/Driver.idl: nothing else of the project is
 * used. Copy it to attach your own robot (docs/drivers.md explains the contract).
 *
 * The "robot" is a point on the plane that offers one primitive:
 *   go_to(target: point {x, y})  -> moves there at --speed m/s (wall clock)
 *
 * Contract, as implemented below:
 *   - every topic is the robot's own: comuros/driver/<robot>/goal, /result, /feedback,
 *     /cancel and /state (a goal naming another robot is DRIVER_REJECTED); a goal past
 *     its header deadline is dropped;
 *   - every goal id gets exactly one result; a repeated id gets the same result again;
 *   - one goal at a time: another goal while busy is DRIVER_REJECTED "busy with goal <id>";
 *   - unknown primitives and wrong arguments are DRIVER_REJECTED naming the signature;
 *   - DriverCancel (goal id empty or the running one) stops the robot and ends the goal
 *     DRIVER_CANCELLED; resume = true continues the cancelled go_to to its target;
 *   - DriverFeedback every 0.5 s while a goal runs; DriverState (keyed by robot,
 *     transient-local, liveliness 3 s) at 10 Hz.
 * Environment: COMUROS_DOMAIN (DDS domain, default 0), COMUROS_PARTITION (DDS partition).
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "Driver.h"

#define MAX_REMEMBERED 64
#define TEXT_SIZE 256

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int signal_number) {
  (void)signal_number;
  stop_requested = 1;
}

static double wall_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec / 1e9;
}

/* What the driver remembers of a finished goal, to answer repeats identically. */
typedef struct {
  char goal_id[TEXT_SIZE];
  comuros_DriverResultCode code;
  char message[TEXT_SIZE];
} remembered_result;

typedef struct {
  const char *robot;
  double speed_mps;
  double x, y, theta;
  double battery;
  double travelled_m;
  /* the running goal */
  int busy;
  char goal_id[TEXT_SIZE];
  comuros_RequestHeader header; /* echoed by the result (strings copied below) */
  char client_id[TEXT_SIZE];
  char request_id[TEXT_SIZE];
  double target_x, target_y;
  double start_distance;
  double next_feedback;
  /* a cancelled go_to, for resume */
  int saved;
  double saved_x, saved_y;
  int resumed; /* the running goal continues a cancelled one */
  /* idempotency */
  remembered_result results[MAX_REMEMBERED];
  int next_result;
  /* DDS */
  dds_entity_t result_writer, feedback_writer, state_writer;
} robot_driver;

static void copy_text(char *out, const char *in) {
  snprintf(out, TEXT_SIZE, "%s", in != NULL ? in : "");
}

static const remembered_result *find_result(const robot_driver *d, const char *goal_id) {
  for (int i = 0; i < MAX_REMEMBERED; ++i) {
    if (d->results[i].goal_id[0] != '\0' && strcmp(d->results[i].goal_id, goal_id) == 0) return &d->results[i];
  }
  return NULL;
}

/* Writes one DriverResult; the header is the request's, so the requester matches it. */
static void send_result(robot_driver *d, const comuros_RequestHeader *header, const char *goal_id,
                        comuros_DriverResultCode code, const char *message, int with_pose) {
  comuros_Arg values[2];
  memset(values, 0, sizeof values);
  comuros_DriverResult result;
  memset(&result, 0, sizeof result);
  result.header = *header;
  result.robot = (char *)d->robot;
  result.goal_id = (char *)goal_id;
  result.code = code;
  result.message = (char *)message;
  if (with_pose) {
    values[0].name = "pose";
    values[0].kind = comuros_ARG_POINT;
    values[0].text = "";
    values[0].x = d->x;
    values[0].y = d->y;
    values[1].name = "theta";
    values[1].kind = comuros_ARG_NUMBER;
    values[1].text = "";
    values[1].number = d->theta;
    result.values._buffer = values;
    result.values._length = result.values._maximum = 2;
  }
  dds_return_t rc = dds_write(d->result_writer, &result);
  if (rc != DDS_RETCODE_OK) fprintf(stderr, "driver-example: result not written: %s\n", dds_strretcode(rc));
}

static void remember(robot_driver *d, const char *goal_id, comuros_DriverResultCode code, const char *message) {
  remembered_result *slot = &d->results[d->next_result];
  d->next_result = (d->next_result + 1) % MAX_REMEMBERED;
  copy_text(slot->goal_id, goal_id);
  slot->code = code;
  copy_text(slot->message, message);
}

/* Ends the running goal with one result. */
static void finish(robot_driver *d, comuros_DriverResultCode code, const char *message) {
  comuros_RequestHeader header = d->header;
  header.client_id = d->client_id;
  header.request_id = d->request_id;
  remember(d, d->goal_id, code, message);
  send_result(d, &header, d->goal_id, code, message, 1);
  d->busy = 0;
}

static void send_feedback(robot_driver *d, double progress, const char *detail) {
  comuros_DriverFeedback feedback;
  memset(&feedback, 0, sizeof feedback);
  feedback.robot = (char *)d->robot;
  feedback.goal_id = d->goal_id;
  feedback.progress = progress;
  feedback.detail = (char *)detail;
  feedback.stamp = wall_now_s();
  (void)dds_write(d->feedback_writer, &feedback);
}

static void on_goal(robot_driver *d, const comuros_DriverGoal *goal) {
  char message[TEXT_SIZE];
  if (goal->header.deadline_unix_s > 0.0 && wall_now_s() > goal->header.deadline_unix_s) return; /* caller gave up */
  if (strcmp(goal->robot, d->robot) != 0) { /* misaddressed: this topic is this robot's */
    snprintf(message, sizeof message, "a goal for robot '%.80s' on comuros/driver/%.80s/goal: not run", goal->robot,
             d->robot);
    send_result(d, &goal->header, goal->goal_id, comuros_DRIVER_REJECTED, message, 0);
    return;
  }
  if (goal->goal_id[0] == '\0') {
    send_result(d, &goal->header, "", comuros_DRIVER_REJECTED, "goal_id is empty: every goal needs a unique id", 0);
    return;
  }
  const remembered_result *known = find_result(d, goal->goal_id);
  const int resuming = goal->resume && known != NULL && known->code == comuros_DRIVER_CANCELLED;
  if (known != NULL && !resuming) { /* a repeat: the same answer */
    send_result(d, &goal->header, goal->goal_id, known->code, known->message, 1);
    return;
  }
  if (d->busy) {
    if (strcmp(d->goal_id, goal->goal_id) == 0) return; /* a repeat of the running goal: answered when it ends */
    snprintf(message, sizeof message, "busy with goal %.200s", d->goal_id);
    send_result(d, &goal->header, goal->goal_id, comuros_DRIVER_REJECTED, message, 0);
    return;
  }
  double tx = 0.0, ty = 0.0;
  /* A resume continues the cancelled go_to when it asks for that one: no arguments, or the same target. */
  const int same_target = goal->args._length == 1 && goal->args._buffer[0].kind == comuros_ARG_POINT &&
                          goal->args._buffer[0].x == d->saved_x && goal->args._buffer[0].y == d->saved_y;
  const int resume_saved = goal->resume && d->saved &&
                           (goal->primitive[0] == '\0' || strcmp(goal->primitive, "go_to") == 0) &&
                           (goal->args._length == 0 || same_target);
  if (resume_saved) {
    tx = d->saved_x;
    ty = d->saved_y;
  } else if (strcmp(goal->primitive, "go_to") != 0) {
    snprintf(message, sizeof message, "unknown primitive '%.80s' for %.80s; expected go_to(target: point {x, y})",
             goal->primitive, d->robot);
    send_result(d, &goal->header, goal->goal_id, comuros_DRIVER_REJECTED, message, 0);
    return;
  } else if (goal->args._length != 1 || goal->args._buffer[0].kind != comuros_ARG_POINT ||
             !isfinite(goal->args._buffer[0].x) || !isfinite(goal->args._buffer[0].y)) {
    send_result(d, &goal->header, goal->goal_id, comuros_DRIVER_REJECTED,
                "wrong arguments; expected go_to(target: point {x, y}) (this robot knows no names)", 0);
    return;
  } else {
    tx = goal->args._buffer[0].x;
    ty = goal->args._buffer[0].y;
  }
  d->busy = 1;
  copy_text(d->goal_id, goal->goal_id);
  d->header = goal->header;
  copy_text(d->client_id, goal->header.client_id);
  copy_text(d->request_id, goal->header.request_id);
  d->target_x = tx;
  d->target_y = ty;
  d->start_distance = hypot(tx - d->x, ty - d->y);
  d->next_feedback = wall_now_s() + 0.5;
  if (resume_saved) d->saved = 0; /* consumed */
  d->resumed = resume_saved;
  fprintf(stderr, "driver-example: %s go_to (%.2f, %.2f)%s\n", d->goal_id, tx, ty, resume_saved ? " (resumed)" : "");
}

static void on_cancel(robot_driver *d, const comuros_DriverCancel *cancel) {
  char message[TEXT_SIZE];
  if (strcmp(cancel->robot, d->robot) != 0 || !d->busy) return;
  if (cancel->goal_id[0] != '\0' && strcmp(cancel->goal_id, d->goal_id) != 0) return;
  d->saved = 1; /* the motion stops here; a resume continues it */
  d->saved_x = d->target_x;
  d->saved_y = d->target_y;
  snprintf(message, sizeof message, "cancelled: %.200s", cancel->reason[0] != '\0' ? cancel->reason : "requested");
  finish(d, comuros_DRIVER_CANCELLED, message);
}

/* Advances the point robot by dt seconds. */
static void step(robot_driver *d, double dt) {
  if (!d->busy) return;
  const double dx = d->target_x - d->x;
  const double dy = d->target_y - d->y;
  const double distance = hypot(dx, dy);
  const double advance = fmin(distance, d->speed_mps * dt);
  if (distance > 1e-9) {
    d->theta = atan2(dy, dx);
    d->x += dx / distance * advance;
    d->y += dy / distance * advance;
    d->travelled_m += advance;
    d->battery = fmax(0.0, 1.0 - 0.002 * d->travelled_m);
  }
  if (distance - advance <= 1e-6) {
    char message[TEXT_SIZE];
    snprintf(message, sizeof message, "%sarrived at (%.2f, %.2f)", d->resumed ? "resumed go_to: " : "", d->target_x,
             d->target_y);
    send_feedback(d, 1.0, message);
    finish(d, comuros_DRIVER_OK, message);
    return;
  }
  const double now = wall_now_s();
  if (now >= d->next_feedback) {
    char detail[TEXT_SIZE];
    snprintf(detail, sizeof detail, "going to (%.2f, %.2f): %.2f m to go", d->target_x, d->target_y,
             distance - advance);
    send_feedback(d, d->start_distance > 0.0 ? 1.0 - (distance - advance) / d->start_distance : 1.0, detail);
    d->next_feedback = now + 0.5;
  }
}

static void publish_state(robot_driver *d) {
  comuros_KeyValue descriptors[1];
  descriptors[0].key = "motion";
  descriptors[0].value = d->busy ? "moving" : "stopped";
  comuros_DriverState state;
  memset(&state, 0, sizeof state);
  state.robot = (char *)d->robot;
  state.pose.x = d->x;
  state.pose.y = d->y;
  state.pose.theta = d->theta;
  state.descriptors._buffer = descriptors;
  state.descriptors._length = state.descriptors._maximum = 1;
  state.battery = d->battery;
  state.stamp = wall_now_s();
  (void)dds_write(d->state_writer, &state);
}

/* The QoS the project's topics use (docs/dds.md): command or state profile. */
static dds_qos_t *topic_qos(int state_profile, int depth) {
  dds_qos_t *qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  if (state_profile) {
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(3));
    /* The state is written every 100 ms; the agent's reader requests a
       deadline, so a writer offering none would never match it (topics.h,
       kDriverStateDeadline: offer at most 2 s). */
    dds_qset_deadline(qos, DDS_SECS(2));
  } else {
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  }
  return qos;
}

static dds_entity_t checked(dds_entity_t entity, const char *what) {
  if (entity < 0) {
    fprintf(stderr, "driver-example: cannot create %s: %s\n", what, dds_strretcode(entity));
    exit(1);
  }
  return entity;
}

static int parse_double(const char *text, double *out) {
  char *end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0' || !isfinite(value)) return 0;
  *out = value;
  return 1;
}

/* The robot's own driver topic: comuros/driver/<robot>/<leaf>. */
static dds_entity_t driver_topic(dds_entity_t participant, const dds_topic_descriptor_t *descriptor, const char *robot,
                                 const char *leaf) {
  char name[256];
  snprintf(name, sizeof name, "comuros/driver/%s/%s", robot, leaf);
  dds_entity_t topic = dds_create_topic(participant, descriptor, name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "comuros-driver-example: cannot create topic %s: %s\n", name, dds_strretcode(topic));
    exit(1);
  }
  return topic;
}

/* Letters, digits, '_' and '-', at most 100 of them: what a topic name can carry everywhere. */
static int robot_name_ok(const char *robot) {
  size_t length = strlen(robot);
  if (length == 0 || length > 100) return 0;
  for (size_t i = 0; i < length; ++i) {
    const char c = robot[i];
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-'))
      return 0;
  }
  return 1;
}

static const char *kUsage = "usage: comuros-driver-example --robot NAME [--x X] [--y Y] [--speed MPS]";

int main(int argc, char **argv) {
  robot_driver d;
  memset(&d, 0, sizeof d);
  d.speed_mps = 0.5;
  d.battery = 1.0;
  for (int i = 1; i < argc; ++i) {
    const char *option = argv[i];
    if (strcmp(option, "--help") == 0) {
      printf("%s\n", kUsage);
      return 0;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "comuros-driver-example: %s needs a value\n%s\n", option, kUsage);
      return 2;
    }
    const char *value = argv[++i];
    int ok = 1;
    if (strcmp(option, "--robot") == 0) d.robot = value;
    else if (strcmp(option, "--x") == 0) ok = parse_double(value, &d.x);
    else if (strcmp(option, "--y") == 0) ok = parse_double(value, &d.y);
    else if (strcmp(option, "--speed") == 0) ok = parse_double(value, &d.speed_mps) && d.speed_mps > 0.0;
    else {
      fprintf(stderr, "comuros-driver-example: unknown option %s\n%s\n", option, kUsage);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "comuros-driver-example: %s: '%s' is not a valid number\n", option, value);
      return 2;
    }
  }
  if (d.robot == NULL || d.robot[0] == '\0') {
    fprintf(stderr, "comuros-driver-example: --robot is required\n%s\n", kUsage);
    return 2;
  }
  if (!robot_name_ok(d.robot)) {
    fprintf(stderr,
            "comuros-driver-example: --robot '%s' cannot name its topics (comuros/driver/<robot>/...): use letters, "
            "digits, '_' and '-' only\n",
            d.robot);
    return 2;
  }
  double domain_value = 0.0;
  const char *domain_text = getenv("COMUROS_DOMAIN");
  if (domain_text != NULL && domain_text[0] != '\0' &&
      (!parse_double(domain_text, &domain_value) || domain_value < 0 || domain_value > 232 ||
       domain_value != floor(domain_value))) {
    fprintf(stderr, "comuros-driver-example: COMUROS_DOMAIN must be an integer in [0, 232], got '%s'\n", domain_text);
    return 2;
  }
  const char *partition = getenv("COMUROS_PARTITION");

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  const dds_entity_t participant =
      checked(dds_create_participant((dds_domainid_t)domain_value, NULL, NULL), "the participant");
  /* The partition lives on the publisher and the subscriber, as in every CoMuRoS process. */
  dds_qos_t *group_qos = dds_create_qos();
  if (partition != NULL && partition[0] != '\0') dds_qset_partition1(group_qos, partition);
  const dds_entity_t publisher = checked(dds_create_publisher(participant, group_qos, NULL), "the publisher");
  const dds_entity_t subscriber = checked(dds_create_subscriber(participant, group_qos, NULL), "the subscriber");
  dds_delete_qos(group_qos);

  dds_qos_t *command = topic_qos(0, 64);
  dds_qos_t *feedback = topic_qos(0, 16);
  dds_qos_t *state = topic_qos(1, 1);
  const dds_entity_t goal_topic = driver_topic(participant, &comuros_DriverGoal_desc, d.robot, "goal");
  const dds_entity_t result_topic = driver_topic(participant, &comuros_DriverResult_desc, d.robot, "result");
  const dds_entity_t feedback_topic = driver_topic(participant, &comuros_DriverFeedback_desc, d.robot, "feedback");
  const dds_entity_t cancel_topic = driver_topic(participant, &comuros_DriverCancel_desc, d.robot, "cancel");
  const dds_entity_t state_topic = driver_topic(participant, &comuros_DriverState_desc, d.robot, "state");
  const dds_entity_t goal_reader = checked(dds_create_reader(subscriber, goal_topic, command, NULL), "goal reader");
  const dds_entity_t cancel_reader = checked(dds_create_reader(subscriber, cancel_topic, command, NULL), "cancel reader");
  d.result_writer = checked(dds_create_writer(publisher, result_topic, command, NULL), "result writer");
  d.feedback_writer = checked(dds_create_writer(publisher, feedback_topic, feedback, NULL), "feedback writer");
  d.state_writer = checked(dds_create_writer(publisher, state_topic, state, NULL), "state writer");
  dds_delete_qos(command);
  dds_delete_qos(feedback);
  dds_delete_qos(state);

  const dds_entity_t waitset = checked(dds_create_waitset(participant), "waitset");
  const dds_entity_t goal_ready = checked(dds_create_readcondition(goal_reader, DDS_ANY_STATE), "goal condition");
  const dds_entity_t cancel_ready = checked(dds_create_readcondition(cancel_reader, DDS_ANY_STATE), "cancel condition");
  (void)dds_waitset_attach(waitset, goal_ready, goal_reader);
  (void)dds_waitset_attach(waitset, cancel_ready, cancel_reader);

  fprintf(stderr, "driver-example: %s ready at (%.2f, %.2f), domain %d, partition '%s'\n", d.robot, d.x, d.y,
          (int)domain_value, partition != NULL ? partition : "");
  double last = wall_now_s();
  double next_state = last;
  while (!stop_requested) {
    (void)dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(20));
    void *samples[16] = {NULL};
    dds_sample_info_t infos[16];
    /* Cancels first: a cancel and a goal arriving together must not leave the robot moving. */
    int count = dds_take(cancel_reader, samples, infos, 16, 16);
    for (int i = 0; i < count; ++i) {
      if (infos[i].valid_data) on_cancel(&d, (const comuros_DriverCancel *)samples[i]);
    }
    if (count > 0) (void)dds_return_loan(cancel_reader, samples, count);
    memset(samples, 0, sizeof samples);
    count = dds_take(goal_reader, samples, infos, 16, 16);
    for (int i = 0; i < count; ++i) {
      if (infos[i].valid_data) on_goal(&d, (const comuros_DriverGoal *)samples[i]);
    }
    if (count > 0) (void)dds_return_loan(goal_reader, samples, count);
    const double now = wall_now_s();
    step(&d, now - last);
    last = now;
    if (now >= next_state) {
      publish_state(&d);
      next_state = now + 0.1;
    }
  }
  if (d.busy) finish(&d, comuros_DRIVER_CANCELLED, "cancelled: driver stopping");
  dds_delete(participant);
  fprintf(stderr, "driver-example: %s stopped\n", d.robot);
  return 0;
}
