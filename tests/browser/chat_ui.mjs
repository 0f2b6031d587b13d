// Drives the comuros-chat page in Debian's headless Chromium (playwright-core).
//   node chat_ui.mjs --url URL --out DIR --scenario demo|fixture
// demo:    against the whole system (comuros up): the canonical mission sent
//          through the page, plan, statuses, the event, the replan, completion,
//          the map, and a reload that must show the same history once.
// fixture: against comuros-chat alone, fed by the test process (a plan with a
//          human step, hostile text): the done button, the composer in both
//          modes, escaping, the event shown next to the plan it caused.
// Exit code 0 only if every check passed; screenshots go to --out.
import assert from 'node:assert/strict';
import {mkdirSync} from 'node:fs';
import {join} from 'node:path';
import {parseArgs} from 'node:util';

import {chromium} from 'playwright-core';

const {values: options} = parseArgs({
  options: {
    url: {type: 'string'},
    out: {type: 'string'},
    scenario: {type: 'string'},
    chromium: {type: 'string', default: process.env.CHROMIUM || '/usr/bin/chromium'},
  },
});
if (!options.url || !options.out || !['demo', 'fixture'].includes(options.scenario)) {
  console.error('usage: node chat_ui.mjs --url URL --out DIR --scenario demo|fixture [--chromium PATH]');
  process.exit(2);
}
mkdirSync(options.out, {recursive: true});

const MINUTE = 60_000;
const log = (...parts) => console.log(`[${new Date().toISOString().slice(11, 23)}]`, ...parts);

async function screenshot(page, name) {
  const file = join(options.out, `${options.scenario}-${name}.png`);
  await page.screenshot({path: file, fullPage: true});
  log('screenshot', file);
}

// Sends `text` through the composer in `mode` (say | event) and waits for the server's answer.
async function send(page, text, mode = 'say') {
  await page.check(`input[name="mode"][value="${mode}"]`);
  await page.fill('#message', text);
  await page.click('#send');
  const expected = mode === 'event' ? 'Event reported.' : 'Sent.';
  await page.waitForFunction((want) => {
    const status = document.getElementById('composer-status');
    return status.textContent === want || status.classList.contains('error');
  }, expected);
  const status = await page.textContent('#composer-status');
  assert.equal(status, expected, `sending "${text}" failed: ${status}`);
  log(`sent (${mode}):`, text);
}

// The board's steps as plain data.
function steps(page) {
  return page.$$eval('[data-step-id]', (nodes) => nodes.map((node) => ({
    id: node.dataset.stepId,
    kind: node.dataset.kind,
    state: node.dataset.state,
    assignees: node.querySelector('.assignees').textContent,
    task: node.querySelector('.task').textContent,
  })));
}

function waitForStep(page, predicate, what, timeout = 2 * MINUTE) {
  log('waiting for', what);
  return page.waitForFunction(predicate, null, {timeout, polling: 200});
}

// Every (assignees, state) the task board has shown since this was called: a
// short step (waffle's move takes about a second) can be over before a poll of
// a loaded browser looks, but each plan update renders in its own task, which
// the observer sees.
async function recordBoard(page) {
  await page.evaluate(() => {
    window.boardSeen = [];
    const note = () => document.querySelectorAll('[data-step-id]').forEach((s) =>
      window.boardSeen.push({assignees: s.querySelector('.assignees').textContent, state: s.dataset.state}));
    new MutationObserver(note).observe(document.body, {subtree: true, childList: true, attributes: true});
  });
}

function waitForBoardToHaveShown(page, assignee, state, timeout = 2 * MINUTE) {
  log('waiting for', assignee, state, '(on the board at any moment)');
  return page.waitForFunction(([who, what]) => window.boardSeen.some((s) => s.assignees.includes(who) && s.state === what),
    [assignee, state], {timeout, polling: 200});
}

async function chatIds(page) {
  return page.$$eval('#chat .msg', (nodes) => nodes.map((node) => node.dataset.id));
}

async function demo(page) {
  await screenshot(page, '01-loaded');
  assert.equal(await page.$$eval('[data-robot]', (nodes) => nodes.length), 3, 'the map shows the three robots');

  await recordBoard(page);
  await send(page, 'waffle go to the bottle');
  // The task manager echoes the command (blue) and answers with the plan (orange), same ref.
  await page.waitForFunction(() => {
    const user = [...document.querySelectorAll('.msg-user')].find((m) => m.textContent.includes('waffle go to the bottle'));
    return user && document.querySelector(`.msg-task_manager[data-ref="${user.dataset.ref}"]`);
  }, null, {timeout: MINUTE});
  await waitForBoardToHaveShown(page, 'waffle', 'IN_PROGRESS');
  await screenshot(page, '02-first-plan');

  await send(page, 'robot_dog carry the green object on your back to (4, 0)');
  await waitForStep(page, () => [...document.querySelectorAll('[data-step-id]')].some((s) =>
    s.querySelector('.assignees').textContent.includes('robot_dog') && s.dataset.state === 'IN_PROGRESS'), 'robot_dog IN_PROGRESS');
  assert.ok(await page.$('.target-mark'), 'the map marks the targets of the running steps');
  await screenshot(page, '03-both-running');

  // The world drops the green object; burger's camera reports it (green); the task manager replans.
  log('waiting for the event');
  await page.waitForSelector('.msg-event', {timeout: 2 * MINUTE});
  const event = await page.$eval('.msg-event', (node) => ({id: node.dataset.id, ref: node.dataset.ref, text: node.textContent}));
  log('event:', event.text);
  assert.match(event.text, /green/i);
  // The plan it caused quotes it, next to the new steps.
  await page.waitForSelector(`.msg-task_manager .trigger-quote[data-trigger="${event.id}"]`, {timeout: MINUTE});
  await waitForStep(page, () => [...document.querySelectorAll('[data-step-id]')].some((s) => s.dataset.kind === 'stop'),
    'stop steps of the replan');
  const replanned = await steps(page);
  log('steps after the replan:', replanned.map((s) => `${s.id}:${s.kind}:${s.assignees}:${s.state}`).join(' | '));
  assert.ok(replanned.some((s) => /sit/i.test(s.task)), 'the replan has the quadruped sit');
  assert.ok(replanned.some((s) => /pick/i.test(s.task)), 'the replan has waffle pick the object');
  await page.click(`.msg-task_manager .trigger-quote[data-trigger="${event.id}"]`);
  await screenshot(page, '04-event-and-replan');

  log('waiting for every goal to complete');
  await page.waitForFunction(() => {
    const goals = [...document.querySelectorAll('.goal[data-goal-id]:not([data-goal-id=""]) > header .state')];
    return goals.length >= 2 && goals.every((g) => g.textContent === 'COMPLETED');
  }, null, {timeout: 3 * MINUTE, polling: 250});
  const finished = await steps(page);
  assert.ok(finished.filter((s) => s.kind === 'task').every((s) => s.state === 'COMPLETED'),
    `every task step completed: ${JSON.stringify(finished)}`);
  await page.waitForFunction(() => {
    const object = document.querySelector('[data-object="green_object"]');
    return object && object.dataset.support === 'robot_dog';
  }, null, {timeout: MINUTE});
  await screenshot(page, '05-completed');

  // A reload shows the whole history again, each message once, in the same order.
  const before = await chatIds(page);
  assert.equal(new Set(before).size, before.length, 'no message shown twice');
  await page.reload();
  await page.waitForSelector('#connection[data-state="live"]');
  await page.waitForFunction((count) => document.querySelectorAll('#chat .msg').length >= count, before.length, {timeout: MINUTE});
  const after = await chatIds(page);
  assert.deepEqual(after.slice(0, before.length), before, 'the same history after a reload');
  assert.equal(new Set(after).size, after.length, 'no message shown twice after a reload');
  await screenshot(page, '06-reloaded');
}

async function fixture(page) {
  // The help request for the human step is highlighted.
  await page.waitForSelector('.msg-help[data-ref="s2"] .help-flag', {timeout: MINUTE});
  // The hostile messages are shown as text and nothing in them ran.
  await page.waitForFunction(() => [...document.querySelectorAll('#chat .msg .text')].some((t) =>
    t.textContent.includes('<img src=x onerror=')), null, {timeout: MINUTE});
  const injected = await page.evaluate(() => ({
    pwned: window.__pwned,
    elements: document.querySelectorAll('#chat img, #chat script, #board img, #board script, #map script, #map foreignObject').length,
  }));
  assert.deepEqual(injected, {pwned: undefined, elements: 0}, 'hostile text stays text');
  const hostileTask = await page.textContent('[data-step-id="s3"] .task');
  assert.ok(hostileTask.includes('<script>'), `the hostile step text is shown literally: ${hostileTask}`);
  // The event is quoted beside the plan it caused.
  await page.waitForSelector('.msg-task_manager .trigger-quote[data-trigger="fixture-event-msg"]');
  // The map: robots, the object, the formation outline of the team step.
  await page.waitForSelector('[data-robot="burger1"]');
  await page.waitForSelector('[data-object="blue_ball"]');
  await page.waitForSelector('polygon.formation[data-team="team-1"]');
  await screenshot(page, '01-human-step');

  // The composer: a command and an event.
  await send(page, 'please hold your positions');
  await send(page, 'the box is empty', 'event');
  const empty = page.locator('#message');
  await empty.fill('   ');
  await page.click('#send');
  await page.waitForSelector('#composer-status.error');

  // The human step's done button (on the board; the help request in the chat has its twin).
  assert.ok(await page.$('.msg-help[data-ref="s2"] .chat-done:not([disabled])'), 'the help request offers done');
  assert.equal(await page.$('[data-step-id="s1"] .done-button'), null, 'robot steps have no done button');
  await page.locator('[data-step-id="s2"] .done-button').click();
  await page.waitForFunction(() => document.querySelector('[data-step-id="s2"] .done-button')?.textContent === 'Reported done ✓');
  await page.waitForFunction(() => {
    const twin = document.querySelector('.msg-help[data-ref="s2"] .chat-done');
    return twin && twin.disabled && twin.textContent === 'Reported done ✓';
  });
  await screenshot(page, '02-done-reported');
}

const browser = await chromium.launch({
  executablePath: options.chromium,
  headless: true,
  // A fresh profile is playwright's default; the rest keeps Chromium off the (closed) network.
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
let failed = false;
try {
  const page = await browser.newPage({viewport: {width: 1440, height: 1000}});
  const problems = [];
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('requestfailed', (request) => {
    if (!request.url().includes('/api/events')) problems.push(`request failed: ${request.url()}`);
  });
  await page.goto(options.url);
  await page.waitForSelector('#connection[data-state="live"]', {timeout: 30_000});
  log('page live at', options.url);
  if (options.scenario === 'demo') await demo(page);
  else await fixture(page);
  assert.deepEqual(problems, [], 'no errors in the page');
  log('all checks passed');
} catch (error) {
  failed = true;
  console.error('FAILED:', error.message);
  for (const page of browser.contexts().flatMap((context) => context.pages())) {
    await screenshot(page, 'failure').catch(() => {});
  }
} finally {
  await browser.close();
}
process.exit(failed ? 1 : 0);
