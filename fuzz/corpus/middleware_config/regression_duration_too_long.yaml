qos:
  topics:
    chat: {lifespan: 1e12s}
