-- The instrument's servo joints with each sample (shaft roll, wrist, finger 1, finger 2; rad), NULL where the
-- track had no instrument driven by the ControlUnit (docs/formats/database.md).
ALTER TABLE samples ADD COLUMN i_roll REAL;
ALTER TABLE samples ADD COLUMN i_wrist REAL;
ALTER TABLE samples ADD COLUMN i_finger1 REAL;
ALTER TABLE samples ADD COLUMN i_finger2 REAL;
