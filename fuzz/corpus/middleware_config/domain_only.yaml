transport: {domain: 3}
