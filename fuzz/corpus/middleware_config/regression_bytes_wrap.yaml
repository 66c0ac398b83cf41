qos:
  topics:
    chat: {max_sample_bytes: 17179869185GiB}
