//! Graphviz DOT export of a genome, in the style of neat-python's `visualize.draw_net`
//! (the thesis's Figures 13, 17 and 20): inputs as grey boxes, outputs as blue circles,
//! hidden nodes as white circles, enabled connections solid, disabled ones dashed,
//! green for positive and red for negative weights, width and label from the weight.

use std::collections::BTreeSet;
use std::fmt::Write;

use crate::config::GenomeConfig;
use crate::genes::NodeKey;
use crate::genome::Genome;
use crate::graphs::required_for_output;

/// What to draw.
#[derive(Debug, Clone, Default)]
pub struct DotOptions {
    /// Names for input pins, `-1` first; missing names show the key.
    pub input_names: Vec<String>,
    /// Names for outputs, `0` first; missing names show the key.
    pub output_names: Vec<String>,
    /// Draw disabled connections (dashed). neat-python's `show_disabled`.
    pub show_disabled: bool,
    /// Leave out hidden nodes that feed no output. neat-python's `prune_unused`.
    pub prune_unused: bool,
}

/// The genome as a DOT digraph.
pub fn to_dot(genome: &Genome, config: &GenomeConfig, options: &DotOptions) -> String {
    let name = |k: NodeKey| -> String {
        let named = if k < 0 {
            options.input_names.get((-k - 1) as usize)
        } else {
            options.output_names.get(k as usize)
        };
        named.cloned().unwrap_or_else(|| k.to_string())
    };
    let used: Option<BTreeSet<NodeKey>> = options.prune_unused.then(|| {
        let enabled: Vec<_> = genome
            .connections
            .values()
            .filter(|c| c.enabled)
            .map(|c| c.key)
            .collect();
        required_for_output(&config.input_keys(), &config.output_keys(), &enabled)
    });
    let shown = |k: NodeKey| config.is_input(k) || used.as_ref().is_none_or(|u| u.contains(&k));

    let mut s = String::new();
    let _ = writeln!(s, "digraph genome_{} {{", genome.key);
    let _ = writeln!(
        s,
        "  node [fontsize=9, height=0.2, width=0.2, fontname=\"Helvetica\"];"
    );
    let _ = writeln!(s, "  {{ rank=source;");
    for k in config.input_keys() {
        let _ = writeln!(
            s,
            "    \"{}\" [shape=box, style=filled, fillcolor=lightgray];",
            escape(&name(k))
        );
    }
    let _ = writeln!(s, "  }}");
    let _ = writeln!(s, "  {{ rank=sink;");
    for k in config.output_keys() {
        let _ = writeln!(
            s,
            "    \"{}\" [shape=circle, style=filled, fillcolor=lightblue];",
            escape(&name(k))
        );
    }
    let _ = writeln!(s, "  }}");
    for &k in genome.nodes.keys() {
        if !config.is_output(k) && shown(k) {
            let _ = writeln!(
                s,
                "  \"{}\" [shape=circle, style=filled, fillcolor=white];",
                escape(&name(k))
            );
        }
    }
    for c in genome.connections.values() {
        let (a, b) = c.key;
        if (!c.enabled && !options.show_disabled) || !shown(a) || !shown(b) {
            continue;
        }
        let style = if c.enabled { "solid" } else { "dashed" };
        let color = if c.weight > 0.0 { "green" } else { "red" };
        let width = 0.1 + (c.weight.abs() / 5.0);
        let _ = writeln!(
            s,
            "  \"{}\" -> \"{}\" [style={style}, color={color}, penwidth={width:.3}, label=\"{:.2}\"];",
            escape(&name(a)),
            escape(&name(b)),
            c.weight
        );
    }
    s.push_str("}\n");
    s
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::genome::NodeIndexer;
    use crate::rng::NeatRng;

    #[test]
    fn names_styles_and_pruning() {
        let config = Config::xor().genome;
        let mut rng = NeatRng::seed_from_u64(0);
        let mut ix = NodeIndexer::new(&config);
        let mut g = Genome::new_initial(1, &config, &mut ix, &mut rng);
        g.mutate_add_node(&config, &mut ix, &mut rng).unwrap();
        let opts = DotOptions {
            input_names: vec!["x\"1".into(), "x2".into()],
            output_names: vec!["xor".into()],
            show_disabled: true,
            prune_unused: false,
        };
        let dot = to_dot(&g, &config, &opts);
        assert!(dot.starts_with("digraph genome_1 {"));
        assert!(dot.contains("\"x\\\"1\" [shape=box"));
        assert!(dot.contains("\"xor\" [shape=circle, style=filled, fillcolor=lightblue]"));
        assert!(dot.contains("\"1\" [shape=circle, style=filled, fillcolor=white]"));
        assert_eq!(
            dot.matches("style=dashed").count(),
            1,
            "the split connection"
        );
        assert_eq!(dot.matches(" -> ").count(), 4);
        let hidden_only = to_dot(
            &g,
            &config,
            &DotOptions {
                show_disabled: false,
                ..opts.clone()
            },
        );
        assert_eq!(hidden_only.matches(" -> ").count(), 3);
        // A dangling hidden node is pruned.
        g.connections.remove(&(1, 0));
        let pruned = to_dot(
            &g,
            &config,
            &DotOptions {
                prune_unused: true,
                ..opts
            },
        );
        assert!(!pruned.contains("fillcolor=white"));
    }
}
