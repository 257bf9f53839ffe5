// The REST API v1 as the page uses it (schema/openapi.yaml): typed bodies, one
// request function, and errors as ApiError values with the problem+json
// fields. The token is held by the caller and sent only in the Authorization
// header, never in a URL.

export interface Question {
  id: string;
  text: string;
  category: string;
}

export interface Candidate {
  id: string;
  value: number;
}

export interface NextQuestion {
  done: boolean;
  turn?: number;
  question?: Question;
  policy?: string;
  value_kind?: string;
  candidates?: Candidate[];
  masked_categories?: string[];
}

export interface Prediction {
  turns: number;
  answers: number;
  label: "MCI" | "NL" | null;
  p_mci: number | null;
  p_nl: number | null;
  tau: number;
  confident_streak: number;
  early_stop: boolean;
  p_mci_low: number | null;
  p_mci_high: number | null;
  outlook_answers: number;
}

export interface SessionSummary {
  session_id: string;
  participant_ref: string;
  mode: "live" | "simulated";
  simulator?: string;
  max_turns: number;
  status: "open" | "ended";
  bundle_id: string;
  created_ms: number;
  turns?: number;
}

export type ChosenBy = "agent" | "clinician";

export interface TranscriptEntry {
  turn: number;
  question_id: string;
  question_text: string;
  response_text: string;
  p_mci: number;
  tau: number;
  chosen_by?: ChosenBy;
}

export interface SessionDetail extends SessionSummary {
  transcript: TranscriptEntry[];
  prediction?: Prediction;
  next_question?: NextQuestion;
  stale?: string;
}

export interface SessionCreated extends SessionSummary {
  next_question: NextQuestion;
}

export interface TurnResult {
  turn: number;
  prediction: Prediction;
  next_question: NextQuestion;
}

export interface SessionEnded extends SessionSummary {
  prediction?: Prediction;
}

export interface SessionList {
  sessions: SessionSummary[];
  next: string | null;
}

export interface PolicyScore {
  policy: string;
  auc: number;
  brier?: number;
}

// The parts of the bundle manifest (GET /v1/model) the page shows.
export interface Model {
  bundle_id: string;
  created?: string;
  corpus?: { dir?: string; participants?: number; mci?: number; source?: "synthetic" | "real" | "unrecorded" };
  participants?: { id: string; label?: string }[];
  environment?: { max_turns?: number };
  stop_rule?: { confidence?: number; min_answers?: number };
  policy?: {
    served?: string;
    protocol?: string;
    k?: number;
    folds?: number;
    people?: number;
    scores?: PolicyScore[];
  };
}

export interface TurnRequest {
  turn: number;
  question_id: string;
  response_text?: string;
  chosen_by?: ChosenBy;
  question_text?: string;
}

export interface CreateSessionRequest {
  participant_ref: string;
  mode: "live" | "simulated";
  simulator?: string;
  max_turns?: number;
}

// A failed call: `status` 0 when the server could not be reached.
export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly type: string,
    readonly detail: string,
    readonly retryAfterS: number | null = null,
  ) {
    super(detail);
    this.name = "ApiError";
  }
  // The last segment of the problem type URI, e.g. "turn-out-of-order".
  get reason(): string {
    const i = this.type.lastIndexOf("/");
    return this.type === "about:blank" ? "" : this.type.slice(i + 1);
  }
}

export type FetchLike = (url: string, init: RequestInit) => Promise<Response>;

async function problemOf(res: Response): Promise<ApiError> {
  let type = "about:blank";
  let detail = res.statusText;
  try {
    const body = (await res.json()) as { type?: string; detail?: string };
    type = body.type ?? type;
    detail = body.detail ?? detail;
  } catch {
    // not problem+json: keep the status text
  }
  const retry = res.headers.get("Retry-After");
  return new ApiError(res.status, type, detail, retry === null ? null : Number(retry));
}

export class ApiClient {
  constructor(
    private readonly token: string,
    private readonly fetchImpl: FetchLike = (u, i) => fetch(u, i),
  ) {}

  private async call<T>(method: string, path: string, body?: unknown): Promise<T> {
    const headers: Record<string, string> = { Authorization: `Bearer ${this.token}` };
    if (body !== undefined) headers["Content-Type"] = "application/json";
    let res: Response;
    try {
      res = await this.fetchImpl(path, {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
        cache: "no-store",
      });
    } catch {
      throw new ApiError(0, "network", "the server could not be reached");
    }
    if (!res.ok) throw await problemOf(res);
    return (await res.json()) as T;
  }

  model(): Promise<Model> {
    return this.call("GET", "/v1/model");
  }
  questions(): Promise<{ questions: Question[] }> {
    return this.call("GET", "/v1/questions");
  }
  listSessions(after = ""): Promise<SessionList> {
    const q = after ? `&after=${encodeURIComponent(after)}` : "";
    return this.call("GET", `/v1/sessions?limit=100${q}`);
  }
  createSession(req: CreateSessionRequest): Promise<SessionCreated> {
    return this.call("POST", "/v1/sessions", req);
  }
  session(id: string): Promise<SessionDetail> {
    return this.call("GET", `/v1/sessions/${encodeURIComponent(id)}`);
  }
  postTurn(id: string, req: TurnRequest): Promise<TurnResult> {
    return this.call("POST", `/v1/sessions/${encodeURIComponent(id)}/turns`, req);
  }
  end(id: string, reason: string): Promise<SessionEnded> {
    return this.call("POST", `/v1/sessions/${encodeURIComponent(id)}/end`, { reason });
  }
}
