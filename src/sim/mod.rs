//! The navigation simulator (issue 5). Placeholder until implemented.
