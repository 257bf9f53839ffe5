-- 0002_turn_chooser: who chose each turn's question, and the text asked.
--
-- chosen_by: 'agent' (the served policy's suggestion; every turn before this
-- migration) or 'clinician' (another catalogue question, picked by the
-- clinician). question_text: the question as actually asked when the
-- clinician reworded it or filled a slot; NULL when the catalogue's text was
-- asked as it is. Both are part of a turn's content: a retry of the same turn
-- must carry the same values.
ALTER TABLE turns ADD COLUMN chosen_by TEXT NOT NULL DEFAULT 'agent'
  CHECK (chosen_by IN ('agent', 'clinician'));
ALTER TABLE turns ADD COLUMN question_text TEXT
  CHECK (question_text IS NULL OR length(question_text) BETWEEN 1 AND 1000);
