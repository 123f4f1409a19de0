terrain: {type: flat, width: 0.08}
