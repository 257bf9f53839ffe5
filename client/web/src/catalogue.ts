// The questions a clinician may pick instead of the suggestion: every
// catalogue question not yet asked, outside the masked categories, not the
// greeting's or goodbye's category; grouped by category and filtered by a
// search over id, text and category.

import type { Question } from "./api.js";

export interface Group {
  category: string;
  questions: Question[];
}

export function askable(all: readonly Question[], asked: ReadonlySet<string>, masked: readonly string[]): Question[] {
  const hidden = new Set([...masked, "goodbye", "greetings"]);
  return all.filter((q) => !asked.has(q.id) && !hidden.has(q.category));
}

export function grouped(questions: readonly Question[], search: string): Group[] {
  const words = search.toLowerCase().split(/\s+/).filter((w) => w !== "");
  const groups = new Map<string, Question[]>();
  for (const q of questions) {
    const hay = `${q.id} ${q.text} ${q.category}`.toLowerCase();
    if (!words.every((w) => hay.includes(w))) continue;
    const list = groups.get(q.category) ?? [];
    list.push(q);
    groups.set(q.category, list);
  }
  return [...groups.entries()]
    .sort(([a], [b]) => a.localeCompare(b))
    .map(([category, qs]) => ({ category, questions: qs }));
}

export function categoryLabel(c: string): string {
  return c.replace(/_/g, " ");
}
