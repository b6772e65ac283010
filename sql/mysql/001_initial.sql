-- ARAMIS recording and knowledge-base store, schema version 1 (MySQL/MariaDB dialect).
-- Kept in step with sql/sqlite/001_initial.sql; docs/formats/database.md describes every column.
-- Units: mm, s, rad, N; times of day are unix seconds (DOUBLE).
-- The migration runner applies the statements in order and records version 1 in schema_version
-- (MySQL commits DDL implicitly, so a failure part-way leaves the tables made so far; see docs/storage.md).

CREATE TABLE schema_version (
  version INT NOT NULL PRIMARY KEY,
  applied_at DOUBLE NOT NULL
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE sessions (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  name VARCHAR(255) NOT NULL,
  setup VARCHAR(255) NOT NULL,
  program VARCHAR(255) NOT NULL,
  operator_name VARCHAR(255) NOT NULL,
  started_at DOUBLE NOT NULL,
  ended_at DOUBLE NULL
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE samples (
  session_id BIGINT NOT NULL,
  track INT NOT NULL,
  seq BIGINT NOT NULL,
  t DOUBLE NOT NULL,
  x DOUBLE NOT NULL, y DOUBLE NOT NULL, z DOUBLE NOT NULL,
  qw DOUBLE NOT NULL, qx DOUBLE NOT NULL, qy DOUBLE NOT NULL, qz DOUBLE NOT NULL,
  j1 DOUBLE NULL, j2 DOUBLE NULL, j3 DOUBLE NULL, j4 DOUBLE NULL, j5 DOUBLE NULL, j6 DOUBLE NULL,
  grip DOUBLE NOT NULL,
  fx DOUBLE NOT NULL, fy DOUBLE NOT NULL, fz DOUBLE NOT NULL,
  pedals INT UNSIGNED NOT NULL,
  switches INT UNSIGNED NOT NULL,
  activity INT NOT NULL,
  PRIMARY KEY (session_id, track, seq),
  FOREIGN KEY (session_id) REFERENCES sessions(id)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE events (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  session_id BIGINT NOT NULL,
  track INT NOT NULL,
  t DOUBLE NOT NULL,
  kind VARCHAR(64) NOT NULL,
  data_json LONGTEXT NOT NULL,
  KEY events_by_session (session_id, t),
  FOREIGN KEY (session_id) REFERENCES sessions(id)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE keyframe_plans (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  name VARCHAR(255) NOT NULL,
  track INT NOT NULL,
  plan_json LONGTEXT NOT NULL,
  created_at DOUBLE NOT NULL
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE tasks (
  name VARCHAR(255) NOT NULL PRIMARY KEY,
  task_json LONGTEXT NOT NULL,
  updated_at DOUBLE NOT NULL
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE trajectories (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  name VARCHAR(255) NOT NULL,
  row_count BIGINT NOT NULL,
  created_at DOUBLE NOT NULL,
  KEY trajectories_by_name (name)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE trajectory_rows (
  trajectory_id BIGINT NOT NULL,
  row_index BIGINT NOT NULL,
  track INT NOT NULL,
  t DOUBLE NOT NULL,
  x DOUBLE NOT NULL, y DOUBLE NOT NULL, z DOUBLE NOT NULL,
  qw DOUBLE NOT NULL, qx DOUBLE NOT NULL, qy DOUBLE NOT NULL, qz DOUBLE NOT NULL,
  grip DOUBLE NOT NULL,
  fx DOUBLE NOT NULL, fy DOUBLE NOT NULL, fz DOUBLE NOT NULL,
  PRIMARY KEY (trajectory_id, row_index),
  FOREIGN KEY (trajectory_id) REFERENCES trajectories(id)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE demonstrations (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  trajectory_id BIGINT NOT NULL,
  task_name VARCHAR(255) NOT NULL,
  accepted TINYINT NOT NULL,
  created_at DOUBLE NOT NULL,
  KEY demonstrations_by_task (task_name),
  FOREIGN KEY (trajectory_id) REFERENCES trajectories(id)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE primitives (
  demonstration_id BIGINT NOT NULL,
  track INT NOT NULL,
  idx INT NOT NULL,
  prim_type VARCHAR(8) NOT NULL CHECK (prim_type IN ('linear', '2d', 'force', 'sync')),
  t0 DOUBLE NOT NULL,
  t1 DOUBLE NOT NULL,
  features_json LONGTEXT NOT NULL,
  PRIMARY KEY (demonstration_id, track, idx),
  FOREIGN KEY (demonstration_id) REFERENCES demonstrations(id)
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;

CREATE TABLE skills (
  id BIGINT NOT NULL AUTO_INCREMENT PRIMARY KEY,
  task_name VARCHAR(255) NOT NULL,
  scene_json LONGTEXT NOT NULL,
  result_json LONGTEXT NOT NULL,
  created_at DOUBLE NOT NULL
) ENGINE=InnoDB DEFAULT CHARSET=utf8mb4;
