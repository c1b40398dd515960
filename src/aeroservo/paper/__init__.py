"""The paper's claims checked against the tables, and the reconstruction search and its answer."""
