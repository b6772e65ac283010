-- The instrument's servo joints with each sample (shaft roll, wrist, finger 1, finger 2; rad), NULL where the
-- track had no instrument driven by the ControlUnit (docs/formats/database.md).
ALTER TABLE samples ADD COLUMN i_roll DOUBLE NULL;
ALTER TABLE samples ADD COLUMN i_wrist DOUBLE NULL;
ALTER TABLE samples ADD COLUMN i_finger1 DOUBLE NULL;
ALTER TABLE samples ADD COLUMN i_finger2 DOUBLE NULL;
