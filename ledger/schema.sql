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

-- Signed checkpoints and tiles (issue 13)
--
-- Leaf bytes (schema 2): canonical JSON {claim_id, kind, payload_sha256, seq,
-- time}; payload_sha256 is the hex SHA-256 of the stored canonical payload. A
-- leaf therefore fits the 65 535-byte limit of a tlog-tiles entry bundle however
-- large the payload; `proofline export tiles` writes the payloads beside the
-- bundles (DIR/payload/N[.p/W], each a big-endian uint32 length and the bytes),
-- and a client checks each against the hash its leaf commits to.
--
-- tree_nodes: the hash of every perfect subtree of height >= 4 (leaves
-- [idx*2^height, (idx+1)*2^height)), written in the transaction that completes
-- it, so that heads, proofs, checkpoints and tiles read O(log n) hashes. verify
-- recomputes every one of them from the leaves.
CREATE TABLE tree_nodes (
  height INTEGER NOT NULL CHECK (height >= 1),
  idx    INTEGER NOT NULL CHECK (idx >= 0),
  hash   BLOB NOT NULL CHECK (length(hash) = 32),
  PRIMARY KEY (height, idx)
) WITHOUT ROWID;

-- checkpoints: C2SP tlog-checkpoint notes signed by the log key (Ed25519), one at
-- the end of every append transaction of a writer holding the key. An entry no
-- checkpoint covers was not written by proofline; the writer refuses to sign
-- over it, and verify names it.
CREATE TABLE checkpoints (
  id   INTEGER PRIMARY KEY NOT NULL,
  size INTEGER NOT NULL CHECK (size >= 0),
  root BLOB NOT NULL CHECK (length(root) = 32),
  note TEXT NOT NULL,
  time TEXT NOT NULL
);

CREATE TRIGGER tree_nodes_no_update BEFORE UPDATE ON tree_nodes
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: subtree hashes are append-only (UPDATE refused)');
END;

CREATE TRIGGER tree_nodes_no_delete BEFORE DELETE ON tree_nodes
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: subtree hashes are append-only (DELETE refused)');
END;

CREATE TRIGGER checkpoints_no_update BEFORE UPDATE ON checkpoints
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: checkpoints are append-only (UPDATE refused)');
END;

CREATE TRIGGER checkpoints_no_delete BEFORE DELETE ON checkpoints
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: checkpoints are append-only (DELETE refused)');
END;
