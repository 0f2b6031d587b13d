// The mission as the task manager tracks it: goals (what users asked for)
// and steps (what robots, teams or humans do), with dependencies and states.
// Pure logic, no DDS: the rules of dispatch, supersession and resumption live
// here so they can be tested on their own.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <comuros_idl/Task.h>

#include "comuros/dds/names.h"

namespace comuros::task_manager {

struct Step {
  std::string id;
  StepKind kind = STEP_TASK;
  std::vector<std::string> assignees;
  std::string task;
  std::vector<std::string> depends_on;
  std::string resumes;  // goal id
  std::string goal;
  std::string team_id;
  TaskState state = TASK_PENDING;
  std::string detail;
  bool dispatched = false;
  std::map<std::string, TaskState> member_states;  // per assignee, for team steps
};

struct Goal {
  std::string id;
  std::string text;
  std::string classification;
  std::string reason;
  std::string origin;  // command id
  std::vector<std::string> assignees;
  bool infeasible = false;
  bool cancelled = false;
  // The last plan that named it gave it no steps and did not find it infeasible:
  // nothing is left to do ("already satisfied"), so without steps it is COMPLETED.
  bool holds = false;
};

// A plan as proposed by the model, already checked (plan_reader.h): ids are
// the model's own ("new1", "s1"); Mission::apply renames them.
struct ProposedGoal {
  std::string id;
  std::string text;
  std::string classification;
  std::string reason;
  std::vector<std::string> steps;
};
struct ProposedStep {
  std::string id;
  StepKind kind = STEP_TASK;
  std::vector<std::string> assignees;
  std::string task;
  std::vector<std::string> depends_on;
  std::string resumes;
  std::string goal;
};
struct ProposedPlan {
  std::vector<ProposedGoal> goals;
  std::vector<ProposedStep> steps;
  std::string message;
  std::vector<std::string> cancel_goals;  // existing goals the user no longer wants
};

class Mission {
 public:
  // Adds the plan. With `supersede`, steps of earlier revisions that have not
  // started are cancelled (replanning replaces them), and so are FAILED steps
  // of goals the plan takes up again. Goals in plan.cancel_goals are cancelled
  // with their unfinished steps. A goal the plan names without steps and not
  // infeasible holds already (COMPLETED unless it has steps); an infeasible goal
  // the plan finds feasible is no longer infeasible. Returns the new step ids.
  std::vector<std::string> apply(const ProposedPlan& plan, const std::string& origin, bool supersede);

  // Steps that may start now: dependencies COMPLETED; STOP steps at once;
  // other steps only when none of their assignees is busy.
  std::vector<std::string> ready_steps() const;
  void mark_dispatched(const std::string& step_id);

  // Whether on_status would accept this report and change something.
  bool accepts_status(const std::string& step_id, const std::string& robot, TaskState state) const;
  // A status report from an assignee. Returns false if it is unknown or stale.
  bool on_status(const std::string& step_id, const std::string& robot, TaskState state, const std::string& detail);
  // A human reports a human step done.
  bool on_human_done(const std::string& step_id);
  // The goal's open human steps (dispatched, not reported done) and nothing
  // else open: what is left of it is a person's to do.
  std::vector<std::string> open_human_steps(const std::string& goal_id) const;
  bool only_humans_work_on(const std::string& goal_id) const;
  // Its open human steps are no longer needed (a robot takes the work back):
  // ended with `detail`, as FAILED, so that the goal is left without work
  // (not COMPLETED by the steps it finished before) and the next plan replaces
  // them as it replaces failed steps. Returns their ids.
  std::vector<std::string> release_human_steps(const std::string& goal_id, const std::string& detail);

  bool robot_busy(const std::string& robot) const;
  // Steps not finished (pending or running) that name this robot.
  std::vector<std::string> unfinished_steps_of(const std::string& robot) const;
  std::optional<std::string> running_step(const std::string& robot) const;

  TaskState goal_state(const std::string& goal_id) const;
  bool all_goals_finished() const;  // every goal COMPLETED, FAILED or infeasible
  bool has_goals() const { return !goals_.empty(); }

  const std::vector<Goal>& goals() const { return goals_; }
  const std::vector<Step>& steps() const { return steps_; }
  const Step* step(const std::string& id) const;
  const Goal* goal(const std::string& id) const;
  std::vector<const Step*> steps_of(const std::string& goal_id) const;  // not cancelled

  // Finished goals beyond the newest `keep` leave the live mission with their
  // steps (the journal keeps them), so the Plan sample, the planning context
  // and every scan here stay bounded however long the system runs. A goal
  // leaves when it is COMPLETED, CANCELLED or infeasible, every one of its
  // steps is finished, and no live step depends on them or resumes it. FAILED
  // goals stay: they wait for a replan (a robot back, the user). Returns the
  // ids of the goals and steps that left.
  struct Retired {
    std::vector<std::string> goals;
    std::vector<std::string> steps;
  };
  // Goals in `kept` stay whatever their state (infeasible goals waiting for a robot to come back).
  Retired retire_finished(std::size_t keep, const std::set<std::string>& kept = {});
  uint64_t retired_goals() const { return retired_goals_; }

  // The live mission as one Plan sample.
  Plan snapshot(const std::string& plan_id, uint32_t revision, const std::string& trigger,
                const std::string& message) const;

 private:
  Step* find_step(const std::string& id);
  Goal* find_goal(const std::string& id);
  void on_step_finished(Step& step);
  bool retirable(const Goal& goal) const;

  std::vector<Goal> goals_;
  std::vector<Step> steps_;
  int next_goal_ = 1;
  int next_step_ = 1;
  uint64_t retired_goals_ = 0;
};

bool is_terminal(TaskState state);

}  // namespace comuros::task_manager
