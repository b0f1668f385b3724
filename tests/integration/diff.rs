//! CLI tests of `flipbook diff`. OWNER: issue 5.
