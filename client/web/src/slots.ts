// Question wording: a catalogue question with a slot ("how often do you go
// <activity>?") is offered with the slot filled by a phrase taken from an
// earlier answer of this session when one fits, and otherwise with an
// editable placeholder ("[activity]"). The phrase comes from what the person
// said, found by cue words ("I go walking" gives "walking"); never from a
// list of expected values. The clinician confirms or edits the result.

const kSlot = /<([a-z_]+)>/g;

export function slotsOf(text: string): string[] {
  return Array.from(text.matchAll(kSlot), (m) => m[1]);
}

// Cue patterns per slot: the first capture group is the phrase, verbatim.
// For people words the interviewer's form is "your X" for "my X".
const kCues: Record<string, RegExp[]> = {
  activity: [/\b(?:go|goes|going|went)\s+((?:[a-z]+\s)?[a-z]+ing)\b/i],
  hobby: [
    /\bmy hobby is\s+([a-z]+(?:\s[a-z]+)?)/i,
    /\bI\s+(?:really\s+)?(?:like|love|enjoy)\s+([a-z]+ing(?:\s(?!and\b|but\b)[a-z]+)?)/i,
  ],
  occupation: [
    /\bI\s+(?:was|worked as|used to be)\s+an?\s+([a-z]+(?:\s(?!and\b|for\b|at\b|in\b)[a-z]+)?)/i,
    /\bI\s+worked\s+(?:in|at)\s+(?:an?\s|the\s)?([a-z]+(?:\s(?!and\b|for\b)[a-z]+)?)/i,
  ],
  so: [/\bmy\s+(wife|husband|partner|late wife|late husband)\b/i],
  family_member: [
    /\bmy\s+(daughter|son|sister|brother|granddaughter|grandson|grandchildren|niece|nephew|mother|father|cousin)\b/i,
  ],
  pet: [/\bmy\s+(dog|cat|bird|parrot|puppy|kitten|fish|rabbit|horse)\b/i],
  place: [/\b(?:went to|been to|visited|live in|lived in)\s+([A-Z][a-z]+(?:\s[A-Z][a-z]+)?)/],
  show: [/\bwatch(?:ed|ing)?\s+((?:the\s)?[a-z]+(?:\s(?!and\b|on\b|with\b)[a-z]+)?)/i],
  new_tech: [/\b(?:my|a|an|the)\s+(tablet|smartphone|smart phone|ipad|iphone|laptop|computer|smart speaker)\b/i],
};

const kYour = new Set(["so", "family_member"]);

// The phrase for `slot` from the latest answer that has one, or null.
export function suggestFill(slot: string, answers: readonly string[]): string | null {
  const cues = kCues[slot] ?? [];
  for (let i = answers.length - 1; i >= 0; --i) {
    for (const cue of cues) {
      const m = cue.exec(answers[i]);
      if (m) return kYour.has(slot) ? `your ${m[1]}` : m[1];
    }
  }
  return null;
}

export interface Wording {
  text: string; // the question with every slot filled or a placeholder
  filled: boolean; // every slot came from an answer
  placeholders: string[]; // the slots left as "[name]"
}

export function wordQuestion(template: string, answers: readonly string[]): Wording {
  const placeholders: string[] = [];
  const text = template.replace(kSlot, (_all, slot: string) => {
    const phrase = suggestFill(slot, answers);
    if (phrase !== null) return phrase;
    placeholders.push(slot);
    return `[${slot}]`;
  });
  return { text, filled: placeholders.length === 0, placeholders };
}

// Whether the text still holds a placeholder the clinician must replace.
export function hasPlaceholder(text: string): boolean {
  return /\[[a-z_]+\]/.test(text);
}
