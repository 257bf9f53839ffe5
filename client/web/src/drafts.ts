// Unsent answers, kept in sessionStorage until the server acknowledges the
// turn, so that a failed submit, a reload, a server restart or an automatic
// sign-out loses nothing typed. Drafts are keyed by the clinician (a short
// SHA-256 of the token: the token itself is never stored with them) and the
// session, so that on a shared computer a draft reappears only for the
// clinician who typed it.

import type { ChosenBy } from "./api.js";

export interface Draft {
  turn: number;
  question_id: string;
  chosen_by: ChosenBy;
  question_text: string; // the text as the clinician will ask it
  text: string; // the answer typed so far
}

// The part of the Web Storage API the store needs (sessionStorage in the page,
// a Map in the unit tests).
export interface StorageLike {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

const kPrefix = "screener.draft.";

export async function clinicianKey(token: string): Promise<string> {
  const digest = await crypto.subtle.digest("SHA-256", new TextEncoder().encode(token));
  return Array.from(new Uint8Array(digest).slice(0, 8), (b) => b.toString(16).padStart(2, "0")).join("");
}

export class DraftStore {
  constructor(
    private readonly storage: StorageLike,
    private readonly clinician: string,
  ) {}

  private key(session: string): string {
    return `${kPrefix}${this.clinician}.${session}`;
  }

  // The draft of `session`, or null (also for unreadable stored text).
  get(session: string): Draft | null {
    const raw = this.storage.getItem(this.key(session));
    if (raw === null) return null;
    try {
      const d = JSON.parse(raw) as Draft;
      return typeof d.turn === "number" && typeof d.text === "string" ? d : null;
    } catch {
      return null;
    }
  }

  // Saves the draft; an empty answer with the question as suggested removes it.
  put(session: string, draft: Draft): void {
    if (draft.text === "" && draft.chosen_by === "agent") {
      this.storage.removeItem(this.key(session));
      return;
    }
    this.storage.setItem(this.key(session), JSON.stringify(draft));
  }

  // Called once the server acknowledged `turn`: removes a draft for it or
  // an earlier turn, keeps one for a later turn.
  acknowledged(session: string, turn: number): void {
    const d = this.get(session);
    if (d !== null && d.turn <= turn) this.storage.removeItem(this.key(session));
  }
}
