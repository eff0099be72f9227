-- Proofline ledger, schema version 1.
--
-- An append-only log: every row of `entries` is a leaf of an RFC 6962 Merkle
-- tree whose index is `seq`. The triggers make UPDATE and DELETE fail for anyone
-- who uses the file through SQLite without first altering the schema; a writer
-- who does alter it is caught by `proofline verify`, which recomputes every leaf
-- hash from the stored fields and every stored tree head from the leaves.
--
-- The application id (0x50524F46, "PROF") and the meta row `magic` tell a
-- ledger from any other SQLite file; `schema_version` lets an older build refuse
-- a newer file instead of misreading it.

PRAGMA application_id = 1347571526;

CREATE TABLE meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);

INSERT INTO meta (key, value) VALUES ('magic', 'proofline-ledger');
INSERT INTO meta (key, value) VALUES ('schema_version', '1');

CREATE TABLE entries (
  seq       INTEGER PRIMARY KEY NOT NULL CHECK (seq >= 0),
  kind      TEXT NOT NULL,
  claim_id  TEXT NOT NULL,
  time      TEXT NOT NULL,
  payload   TEXT NOT NULL,
  leaf_hash BLOB NOT NULL CHECK (length(leaf_hash) = 32)
);

CREATE INDEX entries_by_claim ON entries (claim_id, seq);

-- Signed-tree-head analogue: the root of the first `size` entries at `time`.
CREATE TABLE tree_heads (
  size INTEGER PRIMARY KEY NOT NULL CHECK (size >= 0),
  root BLOB NOT NULL CHECK (length(root) = 32),
  time TEXT NOT NULL
);

CREATE TRIGGER entries_no_update BEFORE UPDATE ON entries
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: entries are append-only (UPDATE refused)');
END;

CREATE TRIGGER entries_no_delete BEFORE DELETE ON entries
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: entries are append-only (DELETE refused)');
END;

CREATE TRIGGER tree_heads_no_update BEFORE UPDATE ON tree_heads
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: tree heads are append-only (UPDATE refused)');
END;

CREATE TRIGGER tree_heads_no_delete BEFORE DELETE ON tree_heads
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: tree heads are append-only (DELETE refused)');
END;
