-- Proofline ledger, schema version 5.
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
--
-- Schema 5 against schema 4 (src/ledger/schema_v4.sql): the claims map. The
-- last entry of every append transaction carries, in its leaf bytes and in the
-- column `claims_map`, the root of an authenticated map from claim id to a
-- digest of all the claim's entries (src/ledger/claims_map.h), kept in the
-- tables claims_map_records and claims_map_nodes below; so every signed
-- checkpoint covers the map as of its size, and a read of one claim proves that
-- the entries the claim index gives it are all of them. The other entries' leaf
-- bytes are schema 4's.
--
-- Schema 4 against schema 3 (src/ledger/schema_v3.sql): the same entries, leaf
-- bytes and tables. What a verdict is unique under is no longer derived from its
-- payload by the schema: the writer passes it with the entry (ledger.h,
-- NewEntry::unique_key; for verdicts, src/claims/verdict_key.h decides which are
-- decisive and spells their key), and the ledger stores it in `slot` and compares
-- it, never reading the payload for it. The unique index holds every entry of a
-- claim (a NULL slot is distinct from every other), so it serves the reads of
-- one claim's entries too.
--
-- Migration: files of schema 2, 3 and 4 stay readable as they are (read-only
-- commands and verify read them against schema_v2.sql, schema_v3.sql and
-- schema_v4.sql). The first writer to open one migrates it in place, in one
-- IMMEDIATE transaction (src/ledger/migration.cc): the entries table is rebuilt
-- with this file's text (a version-2 file's slots computed from the stored
-- payloads by schema 3's own rule), every slot copied but schema 3's -1 - seq (a
-- verdict unique under nothing), which becomes NULL, and claims_map NULL; every
-- row passes this file's CHECK, index and version trigger again, in seq order;
-- the claims map tables are built from every entry, and schema_version becomes
-- 5. No migrated leaf carries a map root: the first signed append after the
-- migration rebuilds the map from the entries (checked against the signed tree)
-- before it writes the first one. The text slots so copied are the keys
-- src/claims/verdict_key.h computes from the same payloads (schema 3's CHECK held
-- them to the payload). The leaf bytes do not change, so checkpoints, proofs and
-- tiles of before stay valid. A file whose schema_version is newer than 5 is
-- refused.
--
-- The append-only triggers below are one statement per table and operation,
-- alike but for their names: SQL has no way to share a trigger body.

PRAGMA application_id = 1347571526;

CREATE TABLE meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);

INSERT INTO meta (key, value) VALUES ('magic', 'proofline-ledger');
INSERT INTO meta (key, value) VALUES ('schema_version', '5');

CREATE TABLE entries (
  seq       INTEGER PRIMARY KEY NOT NULL CHECK (seq >= 0),
  kind      TEXT NOT NULL,
  claim_id  TEXT NOT NULL,
  time      TEXT NOT NULL,
  payload   TEXT NOT NULL,
  leaf_hash BLOB NOT NULL CHECK (length(leaf_hash) = 32),
  -- What the entry is unique under within its claim (no affinity: stored as
  -- written): a claim entry's version, an integer (1 for a registration), held
  -- to the payload by the CHECK below; for any other entry the unique key its
  -- writer passed, text the ledger compares but never derives from the payload,
  -- or NULL when the writer passed none (tree heads always).
  slot,
  -- The claims map root after the transaction this entry ends (its last entry),
  -- else NULL; in the leaf bytes when set (src/ledger/ledger.h, entry_bytes).
  claims_map BLOB CHECK (claims_map IS NULL OR length(claims_map) = 32),
  -- A NULL result would pass a CHECK: coalesce makes it a refusal. Named, so
  -- that SQLite's message names it rather than quoting the expression.
  CONSTRAINT slot_matches_payload CHECK (coalesce(CASE kind
    WHEN 'claim_registered' THEN
      slot IS 1 AND json_extract(payload, '$.id', '$.version') IS json_array(claim_id, 1)
    WHEN 'claim_amended' THEN
      typeof(slot) = 'integer' AND slot > 1
      AND json_extract(payload, '$.id', '$.version') IS json_array(claim_id, slot)
    WHEN 'tree_head' THEN slot IS NULL
    ELSE slot IS NULL OR typeof(slot) = 'text' END, 0))
);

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

-- Integrity constraints
--
-- One writer and no races, enforced by the file itself rather than only by the
-- code that writes it: however many processes append at once, a claim id has
-- exactly one version 1, its versions go up by one without gaps or duplicates,
-- and no two entries of a claim carry the same writer's key (so a job, claim
-- version and inputs_key, has at most one decisive verdict per rerun, whoever
-- writes it with proofline's code). `proofline verify` checks that these objects exist with exactly this
-- text (sqlite_master compared with this file applied to an empty database).
--
-- One entry per (claim id, slot): one registration per id (version 1), one
-- entry per version, and no two entries of a claim under one writer's key (a
-- verdict's key names its job and rerun: one decisive verdict per job and rerun,
-- src/claims/verdict_key.h). NULL slots are distinct, so entries unique under
-- nothing are in the index too: it serves the reads of one claim's entries and
-- the job lookups (a range of keys, src/ledger/job_leases.cc).
CREATE UNIQUE INDEX entries_by_claim_slot ON entries (claim_id, slot);

-- An amendment (version > 1, by the CHECK) follows the version before it, which
-- with the index above makes the versions of an id 1, 2, 3, ... without gaps.
CREATE TRIGGER claims_version_next BEFORE INSERT ON entries
  WHEN NEW.kind = 'claim_amended'
BEGIN
  SELECT RAISE(ABORT, 'proofline ledger: a claim version must be the current version + 1')
    WHERE NOT EXISTS (SELECT 1 FROM entries
                       WHERE claim_id = NEW.claim_id AND slot = NEW.slot - 1);
END;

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

-- The claims map (src/ledger/claims_map.h): one record per claim id that has
-- entries, and the hash of every non-empty node of the depth-16 tree over the
-- buckets (depth 16: a bucket's hash, depth 0: the root), written by every append
-- transaction for the claims it touches. Mutable, and not trusted by itself: the
-- writer checks each bucket and path it updates against the root of the last
-- leaf before it signs, a reader of one claim against the root of the signed
-- checkpoint's last leaf, and verify recomputes both tables from the entries.
CREATE TABLE claims_map_records (
  claim_id      TEXT PRIMARY KEY NOT NULL,
  bucket        INTEGER NOT NULL CHECK (bucket >= 0 AND bucket < 65536),
  entries       INTEGER NOT NULL CHECK (entries > 0),
  claim_entries INTEGER NOT NULL CHECK (claim_entries >= 0),
  chain         BLOB NOT NULL CHECK (length(chain) = 32)
) WITHOUT ROWID;

CREATE INDEX claims_map_records_by_bucket ON claims_map_records (bucket, claim_id);

CREATE TABLE claims_map_nodes (
  depth INTEGER NOT NULL CHECK (depth >= 0 AND depth <= 16),
  idx   INTEGER NOT NULL CHECK (idx >= 0),
  hash  BLOB NOT NULL CHECK (length(hash) = 32),
  PRIMARY KEY (depth, idx)
) WITHOUT ROWID;
