-- Proofline ledger, schema version 3, as shipped until schema 4 replaced it.
--
-- Its statements are kept verbatim: verify compares a version-3 file with this text (read-only
-- commands still read such files; a writer migrates them, see schema.sql), and
-- the migration from schema 2 builds its entries table from it. Never edit it.
--
-- Schema 3 against schema 2 (src/ledger/schema_v2.sql): the same entries, leaf bytes
-- and guarantees, cheaper per row. The column `slot` names what an entry is
-- unique under within its claim, written by the writer and held to the payload
-- by the table's CHECK; one partial unique index on (claim_id, slot) replaces
-- schema 2's four indexes on entries.

PRAGMA application_id = 1347571526;

CREATE TABLE meta (
  key   TEXT PRIMARY KEY NOT NULL,
  value TEXT NOT NULL
);

INSERT INTO meta (key, value) VALUES ('magic', 'proofline-ledger');
INSERT INTO meta (key, value) VALUES ('schema_version', '3');

CREATE TABLE entries (
  seq       INTEGER PRIMARY KEY NOT NULL CHECK (seq >= 0),
  kind      TEXT NOT NULL,
  claim_id  TEXT NOT NULL,
  time      TEXT NOT NULL,
  payload   TEXT NOT NULL,
  leaf_hash BLOB NOT NULL CHECK (length(leaf_hash) = 32),
  -- What the entry is unique under within its claim (no affinity: stored as
  -- written): a claim entry's version (1 for a registration); a decisive verdict
  -- of a job, the job's key, the JSON array text [claim_version,inputs_key,
  -- rerun_of] that json_extract writes; any other verdict of a job (ERROR, or no
  -- verdict), -1 - seq, unique by construction; NULL for a verdict without an
  -- inputs_key (it belongs to no job) and for every other kind.
  slot,
  -- A NULL result would pass a CHECK: coalesce makes it a refusal. Named, so
  -- that SQLite's message names it rather than quoting the expression.
  CONSTRAINT slot_matches_payload CHECK (coalesce(CASE kind
    WHEN 'verdict' THEN CASE
      WHEN typeof(slot) = 'text' THEN
        json_extract(payload, '$.verdict') <> 'ERROR'
        AND slot = json_extract(payload, '$.claim_version', '$.inputs_key', '$.rerun_of')
        AND json_extract(slot, '$[1]') IS NOT NULL
      ELSE slot IS CASE
        WHEN json_extract(payload, '$.inputs_key') IS NULL THEN NULL
        WHEN json_extract(payload, '$.verdict') <> 'ERROR' THEN 'the job key (text)'
        ELSE -1 - seq END
      END
    WHEN 'claim_registered' THEN
      slot IS 1 AND json_extract(payload, '$.id', '$.version') IS json_array(claim_id, 1)
    WHEN 'claim_amended' THEN
      typeof(slot) = 'integer' AND slot > 1
      AND json_extract(payload, '$.id', '$.version') IS json_array(claim_id, slot)
    ELSE slot IS NULL END, 0))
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
-- and a job (claim version, inputs_key) has at most one decisive verdict per
-- rerun. `proofline verify` checks that these objects exist with exactly this
-- text (sqlite_master compared with this file applied to an empty database).
--
-- One entry per (claim id, slot): one registration per id (version 1), one
-- entry per version, one decisive (not ERROR) verdict per job and rerun
-- (`rerun_of` is null for the first measurement and names the decisive verdict a
-- forced rerun repeats; a null inside the key text compares equal, unlike an SQL
-- NULL). It also serves the reads of one claim's entries and the job lookups
-- (a range of job keys). Verdicts without an inputs_key are not in it.
CREATE UNIQUE INDEX entries_by_claim_slot ON entries (claim_id, slot) WHERE slot IS NOT NULL;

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
