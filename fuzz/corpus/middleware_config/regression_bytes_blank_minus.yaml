qos:
  topics:
    chat: {max_sample_bytes: " -5"}
