import assert from "node:assert/strict";
import { test } from "node:test";
import { hasPlaceholder, slotsOf, suggestFill, wordQuestion } from "../../src/slots.js";

test("slot names are read in order", () => {
  assert.deepEqual(slotsOf("when did you meet <so> at <place>?"), ["so", "place"]);
  assert.deepEqual(slotsOf("how are you?"), []);
});

test("a slot is filled verbatim from the latest answer that has a cue", () => {
  const answers = ["well I went fishing last week", "we go bird watching on sundays"];
  assert.equal(suggestFill("activity", answers), "bird watching");
  assert.equal(wordQuestion("how often do you go <activity>?", answers).text, "how often do you go bird watching?");
});

test("people words take the interviewer's form", () => {
  assert.equal(suggestFill("so", ["my husband and I met at a dance"]), "your husband");
});

test("no cue leaves an editable placeholder that blocks sending", () => {
  const w = wordQuestion("how long have you had your <pet>?", ["I am fine thanks"]);
  assert.equal(w.text, "how long have you had your [pet]?");
  assert.equal(w.filled, false);
  assert.deepEqual(w.placeholders, ["pet"]);
  assert.equal(hasPlaceholder(w.text), true);
  assert.equal(hasPlaceholder("how long have you had your dog?"), false);
});

test("an unknown slot type is never guessed", () => {
  assert.equal(suggestFill("picture_object", ["I see a kettle"]), null);
});
