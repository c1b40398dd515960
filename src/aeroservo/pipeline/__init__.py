"""The pipeline's case and tables: the typed case, the catalogue of tables, their builders, the in-process tables and the assumption sweeps."""
