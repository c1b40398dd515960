"""Tools: verify and accept, the command line, the rule graph, the report's pieces and the build's cost estimate."""
