//! Interoperability with fuzzylite (FLL, FLD) and IEC 61131-7 FCL (issue 4). Placeholder until
//! implemented.
