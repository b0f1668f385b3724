//! CLI tests of `flipbook render`. OWNER: issue 3.
