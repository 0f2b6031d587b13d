// The task board: the current plan, goal by goal, each step with its
// assignees, dependencies and status; human steps have a "done" button.

import {el, flash, postJson} from './dom.js';

const TERMINAL = new Set(['COMPLETED', 'FAILED', 'CANCELLED']);

export class BoardView {
  constructor(container, info, callbacks) {
    this.container = container;
    this.info = info;
    this.callbacks = callbacks;       // {showMessage(id), triggerOf(ref) -> message|null, reportedChanged(stepId)}
    this.plan = null;
    this.reported = new Map();        // step id -> 'sending' | 'sent' | error text
  }

  setPlan(plan) {
    this.plan = plan;
    this.render();
  }

  // Reports the human step `stepId` done (UserCommand COMMAND_HUMAN_DONE, ref = step id).
  async reportDone(stepId) {
    if (['sending', 'sent'].includes(this.reported.get(stepId))) return;
    this.setReported(stepId, 'sending');
    try {
      await postJson('/api/done', {step: stepId});
      this.setReported(stepId, 'sent');
    } catch (error) {
      this.setReported(stepId, error.message);
    }
  }

  // 'sending' | 'sent' | an error message | undefined
  doneState(stepId) {
    return this.reported.get(stepId);
  }

  setReported(stepId, state) {
    this.reported.set(stepId, state);
    this.render();
    this.callbacks.reportedChanged(stepId);
  }

  // Outlines the step (a chat chip was clicked).
  show(stepId) {
    const node = this.container.querySelector(`[data-step-id="${CSS.escape(stepId)}"]`);
    if (!node) return;
    node.scrollIntoView({block: 'center', behavior: 'smooth'});
    flash(node, 'highlight');
  }

  render() {
    const plan = this.plan;
    if (!plan || plan.steps.length === 0) {
      this.container.replaceChildren(el('p', {class: 'empty'}, 'No plan yet: send a command.'));
      this.info.replaceChildren();
      return;
    }
    const trigger = plan.trigger ? this.callbacks.triggerOf(plan.trigger) : null;
    this.info.replaceChildren(`revision ${plan.revision}`);
    if (plan.retired_goals > 0) this.info.append(` · ${plan.retired_goals} earlier finished goals not shown`);
    if (trigger) {
      const link = el('button', {type: 'button', class: 'chip plan-trigger', title: 'the latest (re)planning came from this'},
                      `after ${trigger.role === 'event' ? 'event' : 'command'}: ${trigger.text.slice(0, 50)}`);
      link.addEventListener('click', () => this.callbacks.showMessage(trigger.id));
      this.info.append(' · ', link);
    }
    const steps = new Map(plan.steps.map((step) => [step.id, step]));
    const placed = new Set();
    const groups = [];
    for (const goal of plan.goals) {
      const ids = goal.steps.filter((id) => steps.has(id));
      ids.forEach((id) => placed.add(id));
      groups.push(this.goalNode(goal, ids.map((id) => steps.get(id))));
    }
    const others = plan.steps.filter((step) => !placed.has(step.id));
    if (others.length > 0) {
      groups.push(this.goalNode({id: '', text: 'Other steps (stops, recovery)', classification: '', state: ''}, others));
    }
    this.container.replaceChildren(...groups);
  }

  goalNode(goal, steps) {
    return el('section', {class: 'goal', 'data-goal-id': goal.id},
              el('header', {},
                 el('span', {class: 'goal-text'}, goal.text),
                 goal.classification ? el('span', {class: 'class-badge'}, goal.classification) : null,
                 goal.state ? el('span', {class: `state state-${goal.state}`}, goal.state) : null),
              goal.reason && goal.classification === 'infeasible' ? el('p', {class: 'empty'}, goal.reason) : null,
              el('ul', {class: 'steps'}, ...steps.map((step) => this.stepNode(step))));
  }

  stepNode(step) {
    const node = el('li', {class: `step kind-${step.kind}`, 'data-step-id': step.id, 'data-state': step.state,
                           'data-kind': step.kind},
                    el('span', {class: 'step-id'}, step.id),
                    el('span', {class: 'what'},
                       el('span', {class: 'assignees'}, step.assignees.length ? step.assignees.join(', ') : (step.kind === 'human' ? 'a person' : '—')),
                       step.team_id ? ` (team ${step.team_id})` : '', ': ',
                       step.kind === 'task' ? null : el('span', {class: 'kind-badge'}, step.kind.toUpperCase()),
                       el('span', {class: 'task'}, step.kind === 'stop' && step.task === 'stop' ? '' : step.task)),
                    el('span', {class: `state state-${step.state}`}, step.state.replace('_', ' ')));
    if (step.depends_on.length || step.resumes) {
      const parts = [];
      if (step.depends_on.length) parts.push(`after ${step.depends_on.join(', ')}`);
      if (step.resumes) parts.push(`resumes ${step.resumes}`);
      node.append(el('span', {class: 'deps'}, parts.join(' · ')));
    }
    if (step.detail) node.append(el('span', {class: 'detail'}, step.detail));
    if (step.kind === 'human' && !TERMINAL.has(step.state)) node.append(...this.doneControls(step));
    return node;
  }

  doneControls(step) {
    const reported = this.reported.get(step.id);
    const button = el('button', {type: 'button', class: 'done-button', 'data-step': step.id,
                                 disabled: reported === 'sending' || reported === 'sent'},
                      reported === 'sent' ? 'Reported done ✓' : reported === 'sending' ? 'Reporting…' : 'Done');
    button.addEventListener('click', () => this.reportDone(step.id));
    const failed = reported && reported !== 'sending' && reported !== 'sent';
    return failed ? [button, el('span', {class: 'step-error'}, reported)] : [button];
  }
}
