//! Graph searches shared by the stages: the checker's behavior and sensor cycles, the grammar
//! compiler's unit-rule cycles.

/// A cycle [`cycles`] found: the edge `from → to`, `from`'s `index`th, closes it; `stack` is the
/// search's path from where it started to `from`, and holds `to`.
pub struct Cycle {
    pub stack: Vec<usize>,
    pub from: usize,
    pub index: usize,
    pub to: usize,
}

impl Cycle {
    /// The cycle's nodes in order, from `to` round to `to` again.
    pub fn path(&self) -> impl Iterator<Item = usize> + '_ {
        self.stack.iter().copied().skip_while(|&v| v != self.to).chain(std::iter::once(self.to))
    }
}

/// Every back edge of an iterative depth-first search of the graph `edges` (node → the nodes
/// its edges lead to), starting at each unvisited node in order, as the search meets them. Each
/// closes a cycle, and a graph has one exactly when it has a cycle (so a cyclic graph is always
/// reported, though not every one of its cycles need be).
pub fn cycles(edges: &[Vec<usize>]) -> Vec<Cycle> {
    const NEW: u8 = 0;
    const ON_STACK: u8 = 1;
    const DONE: u8 = 2;
    let mut state = vec![NEW; edges.len()];
    let mut found = Vec::new();
    for start in 0..edges.len() {
        if state[start] != NEW {
            continue;
        }
        // (node, index of its next edge)
        let mut stack = vec![(start, 0usize)];
        state[start] = ON_STACK;
        while let Some(&mut (node, ref mut next)) = stack.last_mut() {
            let Some(&to) = edges[node].get(*next) else {
                state[node] = DONE;
                stack.pop();
                continue;
            };
            let index = *next;
            *next += 1;
            match state[to] {
                NEW => {
                    state[to] = ON_STACK;
                    stack.push((to, 0));
                }
                ON_STACK => found.push(Cycle {
                    stack: stack.iter().map(|&(v, _)| v).collect(),
                    from: node,
                    index,
                    to,
                }),
                _ => {}
            }
        }
    }
    found
}
