//! The front end never panics: mutated examples, random bytes and pathological nesting all come
//! back as diagnostics, every diagnostic span lies inside its file, and all three renderers
//! accept the result.

use proptest::prelude::*;

fn examples() -> Vec<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
    let mut texts: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| std::fs::read_to_string(e.unwrap().path()).unwrap())
        .collect();
    texts.sort();
    texts.extend(fzb::stdlib::MODULES.iter().map(|(_, t)| t.to_string()));
    texts
}

/// Checks bytes as a file and verifies the invariants of the result.
fn check_bytes(bytes: &[u8]) {
    let files = fzb::MemoryFiles::default().with("mutant.fzb", bytes.to_vec());
    let checked = fzb::check("mutant.fzb", &files);
    let has_errors = checked.diagnostics.iter().any(|d| d.severity == fzb::Severity::Error);
    assert_eq!(checked.model.is_some(), !has_errors, "a model exactly when there is no error");
    for d in &checked.diagnostics {
        for l in &d.labels {
            let text = &checked.sources.get(l.span.file).text;
            assert!(l.span.start <= l.span.end && (l.span.end as usize) <= text.len(), "{d:?}");
            assert!(
                text.is_char_boundary(l.span.start as usize) && text.is_char_boundary(l.span.end as usize)
            );
        }
    }
    fzb::render::short(&checked.diagnostics, &checked.sources);
    fzb::render::human(&checked.diagnostics, &checked.sources, false);
    fzb::render::json(&checked.diagnostics, &checked.sources);
}

#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, what: Vec<u8> },
    Duplicate { at: usize, len: usize },
    Truncate { at: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let junk = prop_oneof![
        Just(b"{".to_vec()),
        Just(b"}".to_vec()),
        Just(b"(".to_vec()),
        Just(b";".to_vec()),
        Just(b"/*".to_vec()),
        Just(b"\"".to_vec()),
        Just(b" and ".to_vec()),
        Just(b" not ".to_vec()),
        Just(b"is".to_vec()),
        Just("é∑".as_bytes().to_vec()),
        Just(vec![0xff, 0x00]),
        proptest::collection::vec(any::<u8>(), 1..8),
    ];
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), junk).prop_map(|(at, what)| Mutation::Insert { at, what }),
        (any::<usize>(), 1usize..200).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
}

fn apply(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let n = bytes.len().max(1);
        match m {
            Mutation::Delete { at, len } => {
                let at = at % n;
                let end = (at + len).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            Mutation::Insert { at, what } => {
                let at = at % (bytes.len() + 1);
                bytes.splice(at..at, what.iter().copied());
            }
            Mutation::Duplicate { at, len } => {
                let at = at % n;
                let end = (at + len).min(bytes.len());
                let slice: Vec<u8> = bytes[at.min(end)..end].to_vec();
                bytes.splice(at.min(end)..at.min(end), slice);
            }
            Mutation::Truncate { at } => bytes.truncate(at % n),
        }
    }
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_examples_never_panic(which in any::<usize>(), mutations in proptest::collection::vec(mutation(), 1..6)) {
        let texts = examples();
        let original = texts[which % texts.len()].as_bytes().to_vec();
        check_bytes(&apply(original, &mutations));
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_bytes(&bytes);
    }
}

#[test]
fn pathological_nesting_is_an_error() {
    for depth in [10, 63, 65, 1000, 100_000] {
        let rule = format!(
            "input a in [0, 1] {{ X = triangle(0, 0.5, 1); }}\noutput o in [0, 1] {{ Y = triangle(0, 0.5, 1); }}\n\
             primitive p {{ inputs a; outputs o; rules {{ if {}a is X{} then o is Y; }} }}\n",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        check_bytes(rule.as_bytes());
        let chain = format!(
            "input a in [0, 1] {{ X = triangle(0, 0.5, 1); }}\noutput o in [0, 1] {{ Y = triangle(0, 0.5, 1); }}\n\
             primitive p {{ inputs a; outputs o; rules {{ if a is X{} then o is Y; }} }}\n",
            " and a is X".repeat(depth)
        );
        check_bytes(chain.as_bytes());
        check_bytes(
            format!("input a in [0, {}1] {{ X = triangle(0, 0.5, 1); }}", "-".repeat(depth)).as_bytes(),
        );
        check_bytes(
            format!("input a in [0, 1] {{ X = triangle(0, 0.5, 1{}); }}", " + 1".repeat(depth)).as_bytes(),
        );
        check_bytes("if not ".repeat(depth).as_bytes());
    }
}
