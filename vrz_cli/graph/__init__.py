"""Motion graphs: features, transition costs, construction strategies, search."""
