//! CLI tests of `flipbook poses` and the scene loader. OWNER: issue 2.
