-- ARAMIS recording and knowledge-base store, schema version 1 (SQLite dialect).
-- Kept in step with sql/mysql/001_initial.sql; docs/formats/database.md describes every column.
-- Units: mm, s, rad, N; times of day are unix seconds (REAL).
-- The migration runner applies this file in one transaction and records version 1 in schema_version.

CREATE TABLE schema_version (
  version INTEGER NOT NULL PRIMARY KEY,
  applied_at REAL NOT NULL
);

CREATE TABLE sessions (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  setup TEXT NOT NULL,
  program TEXT NOT NULL,
  operator_name TEXT NOT NULL,
  started_at REAL NOT NULL,
  ended_at REAL
);

CREATE TABLE samples (
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  track INTEGER NOT NULL,
  seq INTEGER NOT NULL,
  t REAL NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  j1 REAL, j2 REAL, j3 REAL, j4 REAL, j5 REAL, j6 REAL,
  grip REAL NOT NULL,
  fx REAL NOT NULL, fy REAL NOT NULL, fz REAL NOT NULL,
  pedals INTEGER NOT NULL,
  switches INTEGER NOT NULL,
  activity INTEGER NOT NULL,
  PRIMARY KEY (session_id, track, seq)
) WITHOUT ROWID;

CREATE TABLE events (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  session_id INTEGER NOT NULL REFERENCES sessions(id),
  track INTEGER NOT NULL,
  t REAL NOT NULL,
  kind TEXT NOT NULL,
  data_json TEXT NOT NULL
);
CREATE INDEX events_by_session ON events(session_id, t);

CREATE TABLE keyframe_plans (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  track INTEGER NOT NULL,
  plan_json TEXT NOT NULL,
  created_at REAL NOT NULL
);

CREATE TABLE tasks (
  name TEXT NOT NULL PRIMARY KEY,
  task_json TEXT NOT NULL,
  updated_at REAL NOT NULL
);

CREATE TABLE trajectories (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  name TEXT NOT NULL,
  row_count INTEGER NOT NULL,
  created_at REAL NOT NULL
);
CREATE INDEX trajectories_by_name ON trajectories(name);

CREATE TABLE trajectory_rows (
  trajectory_id INTEGER NOT NULL REFERENCES trajectories(id),
  row_index INTEGER NOT NULL,
  track INTEGER NOT NULL,
  t REAL NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  grip REAL NOT NULL,
  fx REAL NOT NULL, fy REAL NOT NULL, fz REAL NOT NULL,
  PRIMARY KEY (trajectory_id, row_index)
) WITHOUT ROWID;

CREATE TABLE demonstrations (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  trajectory_id INTEGER NOT NULL REFERENCES trajectories(id),
  task_name TEXT NOT NULL,
  accepted INTEGER NOT NULL,
  created_at REAL NOT NULL
);
CREATE INDEX demonstrations_by_task ON demonstrations(task_name);

CREATE TABLE primitives (
  demonstration_id INTEGER NOT NULL REFERENCES demonstrations(id),
  track INTEGER NOT NULL,
  idx INTEGER NOT NULL,
  prim_type TEXT NOT NULL CHECK (prim_type IN ('linear', '2d', 'force', 'sync')),
  t0 REAL NOT NULL,
  t1 REAL NOT NULL,
  features_json TEXT NOT NULL,
  PRIMARY KEY (demonstration_id, track, idx)
);

CREATE TABLE skills (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  task_name TEXT NOT NULL,
  scene_json TEXT NOT NULL,
  result_json TEXT NOT NULL,
  created_at REAL NOT NULL
);
