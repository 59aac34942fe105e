//! Reinforcement learning: composite, modular and monolithic Sarsa(λ) (issue 8). Placeholder
//! until implemented.
