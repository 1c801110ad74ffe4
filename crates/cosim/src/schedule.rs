//! The order in which a Gauss-Seidel master steps the components of a system, from the
//! signal connections between them, with cycles cut where the system's author chose.

use crate::ssp::System;
use std::collections::{BTreeSet, HashMap};

/// The order in which a Gauss-Seidel master steps the components; see
/// [`execution_order`].
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ExecutionOrder {
    /// Indices into [`System::components`], in stepping order.
    pub components: Vec<usize>,
    /// Indices into [`System::connections`] whose target is stepped before their source, so
    /// they carry the value of the previous communication point (the cuts that break cycles).
    pub delayed_connections: Vec<usize>,
}

impl ExecutionOrder {
    /// The component names in stepping order.
    pub fn names<'a>(&self, system: &'a System) -> Vec<&'a str> {
        self.components
            .iter()
            .map(|&index| system.components[index].name.as_str())
            .collect()
    }
}

/// The order in which a Gauss-Seidel master steps the components, from the connections
/// that carry signals from one component to another's input (parameter connections only
/// matter at initialization and do not count; connections with unknown ends are skipped).
///
/// Components come in topological order of those connections, ties going to document
/// order. A cycle is broken deterministically: the strongly connected group that must go
/// first is entered at its member declared first in the SSD, whose inputs from inside the
/// group then come from the previous communication point (they are listed in
/// [`ExecutionOrder::delayed_connections`]); the rest of the group is ordered the same way.
/// So the author of the SSD chooses where a loop is cut by the order of `<ssd:Elements>`.
pub fn execution_order(system: &System) -> ExecutionOrder {
    let index_of: HashMap<&str, usize> = system
        .components
        .iter()
        .enumerate()
        .rev()
        .map(|(index, component)| (component.name.as_str(), index))
        .collect();
    let mut edges = Vec::new();
    for (connection_index, connection) in system.connections.iter().enumerate() {
        let Some(flow) = system.flow(connection) else {
            continue;
        };
        let (Some(from), Some(to)) = (flow.from.element, flow.to.element) else {
            continue;
        };
        let target_is_signal = system
            .connector(Some(to), flow.to.connector)
            .is_some_and(|c| c.kind.is_signal_target());
        // `flow` found both components, so both have an index.
        if let (Some(&from), Some(&to)) = (index_of.get(from), index_of.get(to)) {
            if from != to && target_is_signal {
                edges.push(Edge {
                    from,
                    to,
                    connection: connection_index,
                });
            }
        }
    }
    let mut order = ExecutionOrder::default();
    let nodes: Vec<usize> = (0..system.components.len()).collect();
    order_nodes(&nodes, &edges, &mut order);
    order.delayed_connections.sort_unstable();
    order
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    from: usize,
    to: usize,
    connection: usize,
}

/// Appends `nodes` (ascending) in execution order; see [`System::execution_order`].
fn order_nodes(nodes: &[usize], edges: &[Edge], order: &mut ExecutionOrder) {
    let inside: BTreeSet<usize> = nodes.iter().copied().collect();
    let edges: Vec<Edge> = edges
        .iter()
        .copied()
        .filter(|e| inside.contains(&e.from) && inside.contains(&e.to))
        .collect();
    let groups = strongly_connected_groups(nodes, &edges);
    let group_of: HashMap<usize, usize> = groups
        .iter()
        .enumerate()
        .flat_map(|(group, members)| members.iter().map(move |&node| (node, group)))
        .collect();
    // Kahn's algorithm on the groups, the ready group with the lowest first member going first.
    let mut incoming = vec![0usize; groups.len()];
    let mut successors: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); groups.len()];
    for edge in &edges {
        let (from, to) = (group_of[&edge.from], group_of[&edge.to]);
        if from != to && successors[from].insert(to) {
            incoming[to] += 1;
        }
    }
    let mut ready: BTreeSet<(usize, usize)> = (0..groups.len())
        .filter(|&group| incoming[group] == 0)
        .map(|group| (groups[group][0], group))
        .collect();
    while let Some((_, group)) = ready.pop_first() {
        let members = &groups[group];
        if let [single] = members.as_slice() {
            order.components.push(*single);
        } else {
            let entry = members[0];
            order.components.push(entry);
            order.delayed_connections.extend(
                edges
                    .iter()
                    .filter(|e| e.to == entry && group_of[&e.from] == group)
                    .map(|e| e.connection),
            );
            order_nodes(&members[1..], &edges, order);
        }
        for &next in &successors[group] {
            incoming[next] -= 1;
            if incoming[next] == 0 {
                ready.insert((groups[next][0], next));
            }
        }
    }
}

/// The strongly connected components of the graph, each as ascending node list. Graphs here
/// are a handful of components, so plain reachability is clear and fast enough.
fn strongly_connected_groups(nodes: &[usize], edges: &[Edge]) -> Vec<Vec<usize>> {
    let reach = |from: usize| -> BTreeSet<usize> {
        let mut seen = BTreeSet::from([from]);
        let mut stack = vec![from];
        while let Some(node) = stack.pop() {
            for edge in edges.iter().filter(|e| e.from == node) {
                if seen.insert(edge.to) {
                    stack.push(edge.to);
                }
            }
        }
        seen
    };
    let reachable: HashMap<usize, BTreeSet<usize>> =
        nodes.iter().map(|&node| (node, reach(node))).collect();
    let mut assigned = BTreeSet::new();
    let mut groups = Vec::new();
    for &node in nodes {
        if assigned.contains(&node) {
            continue;
        }
        let group: Vec<usize> = nodes
            .iter()
            .copied()
            .filter(|other| reachable[&node].contains(other) && reachable[other].contains(&node))
            .collect();
        assigned.extend(group.iter().copied());
        groups.push(group);
    }
    groups
}
