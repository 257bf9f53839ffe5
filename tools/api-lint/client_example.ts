// A small client written against the TypeScript types openapi-typescript
// generates from schema/openapi.yaml (generated/openapi.d.ts, made by
// lint.sh, not committed), type-checked with tsc --strict. It checks that a
// generated client gets named operations, typed request and response
// bodies and declared headers; each @ts-expect-error line must stay an
// error, so types that degrade to `any` or `never` fail the check.
import type { components, operations } from "./generated/openapi";

type Schemas = components["schemas"];
type CreateBody = operations["createSession"]["requestBody"]["content"]["application/json"];
type Created = operations["createSession"]["responses"][201]["content"]["application/json"];
type TurnBody = operations["postTurn"]["requestBody"]["content"]["application/json"];
type TurnOk = operations["postTurn"]["responses"][200];
type Prediction = operations["getPrediction"]["responses"][200]["content"]["application/json"];

// mode and max_turns have defaults, so a request may leave them out.
const create: CreateBody = { participant_ref: "P-1" };

function firstTurn(created: Created): TurnBody {
  const next = created.next_question;
  return { turn: next.turn ?? 1, question_id: next.question?.id ?? "", response_text: "fine" };
}

// The outlook: null with p_mci before any answer.
function describe(p: Prediction): string {
  if (p.p_mci === null || p.p_mci_low === null || p.p_mci_high === null) return "no answer yet";
  return `P(MCI) ${p.p_mci.toFixed(2)} (${p.p_mci_low.toFixed(2)}-${p.p_mci_high.toFixed(2)} ` +
    `after ${p.outlook_answers} more)`;
}

function replayed(r: TurnOk): boolean {
  return r.headers["Idempotent-Replay"] === "true";
}

// /v1/model is typed: the bundle manifest.
type Model = operations["getModel"]["responses"][200]["content"]["application/json"];
function modelCard(m: Model): string {
  return `${m.bundle_id}: ${m.corpus.participants} participants (${m.corpus.source ?? "unrecorded"})`;
}

// @ts-expect-error participant_ref is required
const missing: CreateBody = { mode: "live" };
// @ts-expect-error mode is an enum
const badMode: CreateBody = { participant_ref: "P-2", mode: "batch" };
// @ts-expect-error p_mci is a number or null, not a string
const badP: Prediction["p_mci"] = "0.5";

export { create, firstTurn, describe, replayed, modelCard, missing, badMode, badP };
export type { Schemas };
