//! The connection graph: Gauss-Seidel order and algebraic loops.

use crate::system::SystemSpec;

/// Components in an order where every component comes after those feeding
/// it, as far as the graph allows: strongly connected components (Tarjan) in
/// topological order, members of one cycle in declaration order (the cycle is
/// cut by using the previous step's value of the later members).
pub fn component_order(sys: &SystemSpec) -> Vec<usize> {
    let n = sys.components.len();
    let mut succ = vec![Vec::new(); n];
    for c in &sys.connections {
        if c.from.0 != c.to.0 && !succ[c.from.0].contains(&c.to.0) {
            succ[c.from.0].push(c.to.0);
        }
    }
    let sccs = tarjan(&succ);
    // Tarjan yields components in reverse topological order.
    let mut order = Vec::with_capacity(n);
    for mut scc in sccs.into_iter().rev() {
        scc.sort_unstable();
        order.extend(scc);
    }
    order
}

fn tarjan(succ: &[Vec<usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        succ: &'a [Vec<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for i in 0..s.succ[v].len() {
            let w = s.succ[v][i];
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut scc = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                scc.push(w);
                if w == v {
                    break;
                }
            }
            s.out.push(scc);
        }
    }
    let n = succ.len();
    let mut s = State {
        succ,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// A cycle of connections and direct feedthroughs (output depends on input
/// inside an FMU, per its ModelStructure), as `comp.var -> ...`, if any.
pub fn algebraic_loop(sys: &SystemSpec) -> Option<Vec<String>> {
    // Nodes: connected variables. Edges: connections, and input -> output
    // inside a component where the output directly depends on the input.
    let mut nodes: Vec<(usize, usize)> = Vec::new();
    let id = |nodes: &mut Vec<(usize, usize)>, key: (usize, usize)| match nodes
        .iter()
        .position(|k| *k == key)
    {
        Some(i) => i,
        None => {
            nodes.push(key);
            nodes.len() - 1
        }
    };
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for c in &sys.connections {
        let a = id(&mut nodes, c.from);
        let b = id(&mut nodes, c.to);
        edges.push((a, b));
    }
    let snapshot = nodes.clone();
    for (i, &(ci, vi)) in snapshot.iter().enumerate() {
        for (j, &(cj, vj)) in snapshot.iter().enumerate() {
            let same = ci == cj;
            let input_to_output = sys.components[ci].variables()[vi].causality
                == fmi_import::Causality::Input
                && sys.components[cj].variables()[vj].causality != fmi_import::Causality::Input;
            if same
                && input_to_output
                && sys.components[ci]
                    .model
                    .model_description()
                    .output_depends_on(vj, vi)
            {
                edges.push((i, j));
            }
        }
    }
    let n = nodes.len();
    let mut succ = vec![Vec::new(); n];
    for (a, b) in edges {
        succ[a].push(b);
    }
    // Depth-first search for a back edge; the gray path is the cycle.
    let mut color = vec![0u8; n];
    let mut path = Vec::new();
    fn dfs(
        v: usize,
        succ: &[Vec<usize>],
        color: &mut [u8],
        path: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        color[v] = 1;
        path.push(v);
        for &w in &succ[v] {
            if color[w] == 1 {
                let start = path.iter().position(|&p| p == w).unwrap_or(0);
                let mut cycle = path[start..].to_vec();
                cycle.push(w);
                return Some(cycle);
            }
            if color[w] == 0 {
                if let Some(c) = dfs(w, succ, color, path) {
                    return Some(c);
                }
            }
        }
        path.pop();
        color[v] = 2;
        None
    }
    for v in 0..n {
        if color[v] == 0 {
            if let Some(cycle) = dfs(v, &succ, &mut color, &mut path) {
                return Some(
                    cycle
                        .into_iter()
                        .map(|i| sys.column_name(nodes[i].0, nodes[i].1))
                        .collect(),
                );
            }
        }
    }
    None
}
