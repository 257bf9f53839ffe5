// The clinician's page: sign in, start a screening, the interview, the
// summary, the sessions list. State lives in the server; the page keeps the
// token (sessionStorage, for reloads in this tab), the idle limit and the
// drafts of unsent answers (drafts.ts). Routes: "#/" (sessions) and
// "#/session/<id>" (the interview while open, else the summary).

import { ApiClient, ApiError, type Model, type NextQuestion, type Prediction, type Question, type SessionDetail } from "./api.js";
import { askable, categoryLabel, grouped } from "./catalogue.js";
import { renderChart, type ChartOutlook, type ChartPoint } from "./chart.js";
import { clinicianKey, DraftStore, type Draft } from "./drafts.js";
import { IdleTimer } from "./idle.js";
import { explain, sourceText } from "./messages.js";
import { hasPlaceholder, wordQuestion } from "./slots.js";
import { exportLines } from "./transcript.js";

const $ = <T extends HTMLElement>(id: string): T => {
  const e = document.getElementById(id);
  if (e === null) throw new Error(`missing #${id}`);
  return e as T;
};

interface Current {
  session: SessionDetail;
  next: NextQuestion | null;
  question: Question | null; // the question to be asked (suggested or picked)
  chosenBy: "agent" | "clinician";
  points: ChartPoint[];
}

const state: {
  api: ApiClient | null;
  drafts: DraftStore | null;
  idle: IdleTimer | null;
  model: Model | null;
  catalogue: Question[];
  current: Current | null;
  sending: boolean;
} = { api: null, drafts: null, idle: null, model: null, catalogue: [], current: null, sending: false };

// Submit-to-next-question times in ms, for the browser tests' latency figure.
const timings: number[] = [];
(window as unknown as { screenerTimings: number[] }).screenerTimings = timings;

const views = ["signin", "home", "interview", "summary"] as const;
function show(view: (typeof views)[number]): void {
  for (const v of views) $(`view-${v}`).hidden = v !== view;
  $("signout").hidden = view === "signin";
}

function notice(text: string): void {
  const n = $("notice");
  n.textContent = text;
  n.hidden = text === "";
}

// --- Sign in and out ----------------------------------------------------------

async function signIn(token: string, idleMinutes: number): Promise<void> {
  const api = new ApiClient(token);
  state.model = await api.model(); // also checks the token
  state.catalogue = (await api.questions()).questions;
  state.api = api;
  state.drafts = new DraftStore(sessionStorage, await clinicianKey(token));
  sessionStorage.setItem("screener.token", token);
  sessionStorage.setItem("screener.idle", String(idleMinutes));
  state.idle?.stop();
  state.idle = new IdleTimer(idleMinutes, () => signOut("You were signed out after a period without activity. Unsent answers are kept for you."));
  state.idle.start();
}

function signOut(message: string): void {
  state.idle?.stop();
  state.api = null;
  state.current = null;
  sessionStorage.removeItem("screener.token");
  ($("token") as HTMLInputElement).value = "";
  notice(message);
  show("signin");
  $("token").focus();
}

function onSignIn(ev: Event): void {
  ev.preventDefault();
  const token = ($("token") as HTMLInputElement).value.trim();
  const idle = Number(($("idle") as HTMLInputElement).value);
  const err = $("signin-error");
  if (token === "") {
    err.textContent = "Enter your clinician token.";
    return;
  }
  if (!(idle >= 1 && idle <= 240)) {
    err.textContent = "The idle time must be between 1 and 240 minutes.";
    return;
  }
  err.textContent = "";
  signIn(token, idle)
    .then(() => {
      notice("");
      void route();
    })
    .catch((e: unknown) => {
      err.textContent = explain(e);
    });
}

// --- Home: model card, start form, sessions ---------------------------------------

function fact(dl: HTMLElement, term: string, value: string): void {
  const dt = document.createElement("dt");
  dt.textContent = term;
  const dd = document.createElement("dd");
  dd.textContent = value;
  dl.append(dt, dd);
}

function renderModel(m: Model): void {
  const dl = $("model-facts");
  dl.replaceChildren();
  const c = m.corpus ?? {};
  fact(dl, "Trained on", `${c.participants ?? "?"} people (${c.mci ?? "?"} with MCI), corpus "${c.dir ?? "?"}"`);
  fact(dl, "Training data", sourceText(c.source));
  const p = m.policy ?? {};
  const served = (p.scores ?? []).find((s) => s.policy === p.served);
  fact(dl, "Question policy", `${p.served ?? "?"}, chosen on held-out folds (${p.protocol ?? "?"} protocol)`);
  if (served)
    fact(dl, `Held-out after ${p.k ?? "?"} questions`, `AUC ${served.auc.toFixed(2)}` + (served.brier === undefined ? "" : `, Brier score ${served.brier.toFixed(3)} (lower is better calibrated)`));
  fact(dl, "Model", `${m.bundle_id}${m.created ? `, trained ${m.created}` : ""}`);
}

function renderStartForm(m: Model): void {
  const sel = $("simulator") as HTMLSelectElement;
  sel.replaceChildren(...(m.participants ?? []).map((p) => new Option(`${p.id}${p.label ? ` (${p.label})` : ""}`, p.id)));
  const budget = $("budget") as HTMLInputElement;
  const most = m.environment?.max_turns ?? 35;
  budget.max = String(most);
  if (budget.value === "") budget.value = String(most);
}

async function renderSessions(): Promise<void> {
  const body = $("sessions").querySelector("tbody") as HTMLElement;
  const list = await state.api!.listSessions();
  body.replaceChildren(
    ...list.sessions.map((s) => {
      const tr = document.createElement("tr");
      for (const text of [s.participant_ref, new Date(s.created_ms).toLocaleString(), s.mode, s.status, String(s.turns ?? "")]) {
        const td = document.createElement("td");
        td.textContent = text;
        tr.append(td);
      }
      const td = document.createElement("td");
      const a = document.createElement("a");
      a.href = `#/session/${encodeURIComponent(s.session_id)}`;
      a.textContent = s.status === "open" ? `Resume ${s.participant_ref}` : `Open ${s.participant_ref}`;
      td.append(a);
      tr.append(td);
      return tr;
    }),
  );
}

async function showHome(): Promise<void> {
  show("home");
  renderModel(state.model!);
  renderStartForm(state.model!);
  try {
    $("sessions-error").textContent = "";
    await renderSessions();
  } catch (e) {
    $("sessions-error").textContent = explain(e);
  }
}

function onStart(ev: Event): void {
  ev.preventDefault();
  const form = $("start-form") as HTMLFormElement;
  const data = new FormData(form);
  const ref = String(data.get("participant") ?? "").trim();
  const mode = data.get("mode") === "simulated" ? "simulated" : "live";
  const budget = Number(data.get("budget"));
  const err = $("start-error");
  if (ref === "") {
    err.textContent = "Enter a participant reference.";
    $("participant").focus();
    return;
  }
  err.textContent = "";
  state
    .api!.createSession({
      participant_ref: ref,
      mode,
      max_turns: budget,
      ...(mode === "simulated" ? { simulator: String(data.get("simulator")) } : {}),
    })
    .then((s) => {
      location.hash = `#/session/${encodeURIComponent(s.session_id)}`;
    })
    .catch((e: unknown) => {
      err.textContent = explain(e);
    });
}

// --- The interview ------------------------------------------------------------------

function pointsOf(s: SessionDetail): ChartPoint[] {
  return s.transcript.map((t) => ({ turn: t.turn, p_mci: t.p_mci }));
}

function confidence(): number {
  return state.model?.stop_rule?.confidence ?? 0.7;
}

function answersSoFar(): string[] {
  return state.current?.session.transcript.map((t) => t.response_text) ?? [];
}

function outlookOf(p: Prediction | undefined): ChartOutlook | undefined {
  if (!p || p.p_mci_low === null || p.p_mci_high === null) return undefined;
  return { low: p.p_mci_low, high: p.p_mci_high, ahead: p.outlook_answers };
}

// The uncertainty in words: where P(MCI) is likely to end if the rest of
// the budget is asked.
function outlookText(p: Prediction): string {
  const o = outlookOf(p);
  if (!o || o.ahead <= 0) return "";
  return ` If the ${o.ahead} question${o.ahead === 1 ? "" : "s"} left are asked, it will likely (80%) end between ${o.low.toFixed(2)} and ${o.high.toFixed(2)}.`;
}

function renderPrediction(c: Current): void {
  const p = c.session.prediction;
  const text = $("pred-text");
  if (!p || p.p_mci === null) {
    text.textContent = "No answer yet.";
  } else {
    const sure = Math.max(p.p_mci, 1 - p.p_mci) >= confidence() ? "confident" : "not confident";
    text.textContent = `P(MCI) ${p.p_mci.toFixed(2)}: leans ${p.label === "MCI" ? "MCI" : "no MCI"} (${sure}), from ${p.answers} answer${p.answers === 1 ? "" : "s"}.` + outlookText(p);
  }
  $("pred-chart").replaceChildren(renderChart(c.points, c.session.max_turns + 1, confidence(), outlookOf(p)));
  const adv = $("early-stop");
  adv.hidden = !p?.early_stop;
  adv.textContent = p?.early_stop ? "The stop rule advises that more questions are unlikely to change the prediction: you may end the session." : "";
}

function renderWhy(n: NextQuestion): void {
  const kind = n.value_kind === "q_value" ? "expected return (the agent's value)" : "expected information about MCI (nats)";
  $("why-text").textContent = n.candidates?.length
    ? `The ${n.policy} policy ranks the questions it may ask now by ${kind}. Its top candidates:`
    : "The greeting is always asked first.";
  const byId = new Map(state.catalogue.map((q) => [q.id, q]));
  $("why-list").replaceChildren(
    ...(n.candidates ?? []).map((c) => {
      const li = document.createElement("li");
      li.textContent = `${byId.get(c.id)?.text ?? c.id} (${c.value.toFixed(3)})`;
      return li;
    }),
  );
}

function setQuestion(c: Current, q: Question, chosenBy: "agent" | "clinician", askedText?: string): void {
  c.question = q;
  c.chosenBy = chosenBy;
  $("iv-chooser").textContent = chosenBy === "agent" ? "Suggested by the system" : "Chosen by you";
  const asked = askedText ?? wordQuestion(q.text, answersSoFar()).text;
  ($("asked") as HTMLInputElement).value = asked;
  $("question").textContent = asked;
}

function renderInterview(c: Current, draft: Draft | null): void {
  const s = c.session;
  const n = c.next!;
  $("iv-participant").textContent = s.participant_ref;
  $("iv-progress").textContent = `question ${Math.max(0, (n.turn ?? 1) - 1)} of ${s.max_turns} (turn ${n.turn})`;
  const simulated = s.mode === "simulated";
  $("answer").hidden = simulated;
  $("answer-label").hidden = simulated;
  $("send").textContent = simulated ? "Next simulated answer" : "Send answer";
  $("run-all").hidden = !simulated;
  renderWhy(n);
  const picked = draft && draft.turn === n.turn ? state.catalogue.find((q) => q.id === draft.question_id) : undefined;
  if (picked && draft) setQuestion(c, picked, draft.chosen_by, draft.question_text);
  else setQuestion(c, n.question!, "agent");
  ($("answer") as HTMLTextAreaElement).value = draft && draft.turn === n.turn ? draft.text : "";
  $("picker").hidden = true;
  ($("skip") as HTMLButtonElement).disabled = (n.candidates?.length ?? 0) < 2;
  ($("pick-open") as HTMLButtonElement).disabled = n.turn === 1;
  renderPrediction(c);
}

function saveDraft(): void {
  const c = state.current;
  if (!c?.next?.turn || !c.question || !state.drafts) return;
  state.drafts.put(c.session.session_id, {
    turn: c.next.turn,
    question_id: c.question.id,
    chosen_by: c.chosenBy,
    question_text: ($("asked") as HTMLInputElement).value,
    text: ($("answer") as HTMLTextAreaElement).value,
  });
}

async function openSession(id: string): Promise<void> {
  const s = await state.api!.session(id);
  const next = s.next_question ?? null;
  state.current = { session: s, next, question: null, chosenBy: "agent", points: pointsOf(s) };
  if (s.status === "open" && next && !next.done) {
    show("interview");
    renderInterview(state.current, state.drafts!.get(id));
    $("answer").focus();
  } else {
    showSummary(s);
  }
}

function turnRequestOf(c: Current) {
  const asked = ($("asked") as HTMLInputElement).value.trim();
  const word = wordQuestion(c.question!.text, answersSoFar()).text;
  const live = c.session.mode === "live";
  const reworded = live && asked !== "" && asked !== c.question!.text && !(asked === word && word === c.question!.text);
  return {
    turn: c.next!.turn!,
    question_id: c.question!.id,
    ...(c.session.mode === "live" ? { response_text: ($("answer") as HTMLTextAreaElement).value } : {}),
    ...(c.chosenBy === "clinician" ? { chosen_by: "clinician" as const } : {}),
    ...(reworded ? { question_text: asked } : {}),
  };
}

// A live turn needs an answer and a question without placeholders (it was
// asked of a person); a simulated one is answered by the simulator.
function checkBeforeSend(c: Current): string {
  if (c.session.mode !== "live") return "";
  if (($("answer") as HTMLTextAreaElement).value.trim() === "") return "Type the answer first.";
  if (hasPlaceholder(($("asked") as HTMLInputElement).value)) return "Replace the [placeholder] in the question with the words you used.";
  return "";
}

async function sendTurn(): Promise<boolean> {
  const c = state.current;
  if (!c || !c.next || c.next.done || state.sending) return false;
  const err = $("turn-error");
  err.textContent = checkBeforeSend(c);
  if (err.textContent !== "") return false;
  saveDraft();
  state.sending = true;
  const t0 = performance.now();
  try {
    const r = await state.api!.postTurn(c.session.session_id, turnRequestOf(c));
    state.drafts!.acknowledged(c.session.session_id, r.turn);
    c.session = await state.api!.session(c.session.session_id);
    c.next = r.next_question;
    c.points = pointsOf(c.session);
    if (c.next.done) {
      showSummary(c.session);
    } else {
      renderInterview(c, null);
      timings.push(performance.now() - t0);
      if (c.session.mode === "live") $("answer").focus();
    }
    return !c.next.done;
  } catch (e) {
    err.textContent = explain(e);
    if (e instanceof ApiError && e.status === 401) signOut(explain(e));
    return false;
  } finally {
    state.sending = false;
  }
}

async function runAll(): Promise<void> {
  while (await sendTurn()) {
    // one simulated turn at a time, each shown
  }
}

function onAnswerKey(ev: KeyboardEvent): void {
  if (ev.key === "Enter" && !ev.shiftKey && !ev.isComposing) {
    ev.preventDefault();
    void sendTurn();
  }
}

function endSession(): void {
  const c = state.current;
  if (!c) return;
  state
    .api!.end(c.session.session_id, "ended by clinician")
    .then(() => state.api!.session(c.session.session_id))
    .then((s) => showSummary(s))
    .catch((e: unknown) => {
      $("turn-error").textContent = explain(e);
    });
}

// --- Picking another question ------------------------------------------------------------

function renderPicker(): void {
  const c = state.current!;
  const asked = new Set(c.session.transcript.map((t) => t.question_id));
  const groups = grouped(askable(state.catalogue, asked, c.next?.masked_categories ?? []), ($("pick-search") as HTMLInputElement).value);
  const list = $("pick-list") as HTMLSelectElement;
  list.replaceChildren(
    ...groups.map((g) => {
      const og = document.createElement("optgroup");
      og.label = categoryLabel(g.category);
      og.append(...g.questions.map((q) => new Option(q.text, q.id)));
      return og;
    }),
  );
  if (list.options.length > 0) list.selectedIndex = 0;
}

function usePicked(): void {
  const id = ($("pick-list") as HTMLSelectElement).value;
  const q = state.catalogue.find((x) => x.id === id);
  if (!q || !state.current) return;
  setQuestion(state.current, q, "clinician");
  $("picker").hidden = true;
  saveDraft();
  $("asked").focus();
}

function skipSuggestion(): void {
  const c = state.current;
  const second = c?.next?.candidates?.[1];
  const q = second && state.catalogue.find((x) => x.id === second.id);
  if (!c || !q) return;
  setQuestion(c, q, "clinician");
  saveDraft();
  $("answer").focus();
}

// --- The summary ----------------------------------------------------------------------

function showSummary(s: SessionDetail): void {
  state.current = { session: s, next: s.next_question ?? null, question: null, chosenBy: "agent", points: pointsOf(s) };
  show("summary");
  const dl = $("summary-facts");
  dl.replaceChildren();
  const p = s.prediction;
  fact(dl, "Participant", s.participant_ref);
  fact(dl, "Prediction", p?.label ? (p.label === "MCI" ? "leans MCI" : "leans no MCI") : "no answer");
  if (p?.p_mci !== null && p?.p_mci !== undefined) fact(dl, "P(MCI)", p.p_mci.toFixed(2));
  fact(dl, "Questions used", `${Math.max(0, s.transcript.length - 1)} of ${s.max_turns} (plus the greeting)`);
  const resumable = s.status === "open" && !!s.next_question && !s.next_question.done;
  fact(dl, "Status", s.status === "ended" ? "ended" : resumable ? "open (can be resumed)" : "open, question budget used (end it to close)");
  $("summary-chart").replaceChildren(renderChart(pointsOf(s), s.max_turns + 1, confidence()));
  const body = $("transcript").querySelector("tbody") as HTMLElement;
  body.replaceChildren(...s.transcript.map((t) => transcriptRow(t.turn, t.question_text, t.chosen_by ?? "agent", t.response_text, t.p_mci)));
  $("resume").hidden = !resumable;
  $("export-note").textContent = "";
  $("summary-title").focus();
}

function transcriptRow(turn: number, q: string, by: string, a: string, p: number): HTMLTableRowElement {
  const tr = document.createElement("tr");
  for (const text of [String(turn), q, by === "clinician" ? "clinician" : "system", a, p.toFixed(2)]) {
    const td = document.createElement("td");
    td.textContent = text;
    tr.append(td);
  }
  return tr;
}

function exportSession(): void {
  const s = state.current?.session;
  if (!s) return;
  const lines = exportLines(s);
  if (lines.length === 0) {
    $("export-note").textContent = "A simulated session has no typed text to export.";
    return;
  }
  const url = URL.createObjectURL(new Blob([lines.join("\n") + "\n"], { type: "application/x-ndjson" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = `${s.session_id}.jsonl`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
  $("export-note").textContent = `Exported ${lines.length} lines to ${a.download}.`;
}

// --- Routing and wiring -----------------------------------------------------------------

async function route(): Promise<void> {
  if (!state.api) {
    show("signin");
    return;
  }
  const m = /^#\/session\/(.+)$/.exec(location.hash);
  try {
    if (m) await openSession(decodeURIComponent(m[1]));
    else await showHome();
  } catch (e) {
    if (e instanceof ApiError && e.status === 401) return signOut(explain(e));
    await showHome();
    notice(explain(e));
  }
}

function wire(): void {
  $("signin-form").addEventListener("submit", onSignIn);
  $("signout").addEventListener("click", () => signOut("Signed out. Unsent answers are kept for you."));
  $("start-form").addEventListener("submit", onStart);
  $("start-form").addEventListener("change", () => {
    const sim = (document.querySelector('input[name="mode"]:checked') as HTMLInputElement).value === "simulated";
    ($("simulator") as HTMLSelectElement).disabled = !sim;
  });
  $("answer-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    void sendTurn();
  });
  $("answer").addEventListener("keydown", onAnswerKey);
  $("answer").addEventListener("input", saveDraft);
  $("asked").addEventListener("input", () => {
    $("question").textContent = ($("asked") as HTMLInputElement).value;
    saveDraft();
  });
  $("run-all").addEventListener("click", () => void runAll());
  $("end").addEventListener("click", endSession);
  $("pick-open").addEventListener("click", () => {
    $("picker").hidden = false;
    renderPicker();
    $("pick-search").focus();
  });
  $("pick-search").addEventListener("input", renderPicker);
  $("pick-use").addEventListener("click", usePicked);
  $("pick-list").addEventListener("dblclick", usePicked);
  $("pick-cancel").addEventListener("click", () => {
    if (state.current?.next?.question) setQuestion(state.current, state.current.next.question, "agent");
    $("picker").hidden = true;
    saveDraft();
  });
  $("skip").addEventListener("click", skipSuggestion);
  $("export").addEventListener("click", exportSession);
  $("resume").addEventListener("click", () => void openSession(state.current!.session.session_id));
  $("back").addEventListener("click", () => {
    location.hash = "#/";
    void route();
  });
  window.addEventListener("hashchange", () => void route());
  for (const ev of ["keydown", "pointerdown", "touchstart"]) document.addEventListener(ev, () => state.idle?.touch(), { passive: true });
}

async function boot(): Promise<void> {
  wire();
  const token = sessionStorage.getItem("screener.token");
  if (token) {
    try {
      await signIn(token, Number(sessionStorage.getItem("screener.idle") ?? "15"));
    } catch (e) {
      notice(explain(e));
    }
  }
  await route();
}

void boot();
