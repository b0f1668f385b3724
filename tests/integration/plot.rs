//! CLI tests of `flipbook plot`. OWNER: issue 4.
