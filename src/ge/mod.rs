//! Grammatical evolution of composite rulesets (seed §5.2, §6.5): grammars derived from `.fzb`
//! composites, and the evolutionary run. Placeholder until implemented.
