-- Proofline ledger, schema version 2, as shipped until schema 3 replaced it.
--
-- Its statements are kept verbatim: verify compares a version-2 file with this text (read-only
-- commands still read such files; a writer migrates them, see schema.sql), and
-- the tests and benchmarks build version-2 files from it. Never edit it.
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
INSERT INTO meta (key, value) VALUES ('schema_version', '2');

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

-- Integrity constraints (issue 12)
--
-- One writer and no races, enforced by the file itself rather than only by the
-- code that writes it: however many processes append at once, a claim id has
-- exactly one version 1, its versions go up by one without gaps or duplicates,
-- and a job (claim version, inputs_key) has at most one decisive verdict per
-- rerun. `proofline verify` checks that these objects exist with exactly this
-- text (sqlite_master compared with this file applied to an empty database).

-- One claim_registered entry per claim id: the loser of two concurrent
-- registrations is refused, whatever rule it carried.
CREATE UNIQUE INDEX claims_registered_once ON entries (claim_id)
  WHERE kind = 'claim_registered';

-- One entry per (claim id, version).
CREATE UNIQUE INDEX claims_version_once ON entries (claim_id, json_extract(payload, '$.version'))
  WHERE kind IN ('claim_registered', 'claim_amended');

-- A registration is version 1 of the id it names; an amendment is the current
-- version + 1 of a registered claim.
CREATE TRIGGER claims_version_next BEFORE INSERT ON entries
  WHEN NEW.kind IN ('claim_registered', 'claim_amended')
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: a claim entry must name its own claim id')
    WHERE json_extract(NEW.payload, '$.id') IS NOT NEW.claim_id;
  SELECT RAISE(ABORT, 'proofline ledger: version 1 is a registration, later versions amendments')
    WHERE (NEW.kind = 'claim_registered') <> (json_extract(NEW.payload, '$.version') IS 1);
  SELECT RAISE(ABORT, 'proofline ledger: a claim version must be the current version + 1')
    WHERE json_extract(NEW.payload, '$.version') IS NOT
          (SELECT COALESCE(MAX(json_extract(payload, '$.version')), 0) + 1 FROM entries
            WHERE claim_id = NEW.claim_id AND kind IN ('claim_registered', 'claim_amended'));
END;

-- One decisive (not ERROR) verdict per job and rerun: `rerun_of` is null for the
-- first measurement and names the decisive verdict a forced rerun repeats. One
-- json_extract with three paths gives the key as one JSON array text, such as
-- [1,"5f3a...",null] (a null inside it compares equal, unlike an SQL NULL). A
-- verdict entry without an inputs_key belongs to no job and is not constrained.
CREATE UNIQUE INDEX verdicts_decisive_once ON entries (
    claim_id, json_extract(payload, '$.claim_version', '$.inputs_key', '$.rerun_of'))
  WHERE kind = 'verdict' AND json_extract(payload, '$.verdict') <> 'ERROR'
    AND json_extract(payload, '$.inputs_key') IS NOT NULL;

-- Jobs being run now, so that concurrent runs do not launch the same job twice.
-- Mutable and outside the Merkle log: a lease is a lock, not a record. A lease
-- whose holder died (same host: no such pid, or another process start) or whose
-- `expires` (Unix seconds) has passed may be taken over.
CREATE TABLE job_leases (
  claim_id      TEXT NOT NULL,
  claim_version INTEGER NOT NULL,
  inputs_key    TEXT NOT NULL,
  host          TEXT NOT NULL,
  pid           INTEGER NOT NULL,
  process_start TEXT NOT NULL,
  expires       INTEGER NOT NULL,
  PRIMARY KEY (claim_id, claim_version, inputs_key)
);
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
