nodes: many
