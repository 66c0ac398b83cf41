transport:
  vendor: cyclonedds            # or fastdds; an unknown name lists the compiled-in ones
  domain: 7                     # 0..232
  vendor_xml: cyclone.xml       # optional: passed to the vendor for what the YAML does not cover
  network:                      # rendered into both vendors' configuration
    interfaces: [lo]            # names or IPv4 addresses; default: the vendor's choice
    multicast: false            # unicast discovery only
    initial_peers: [127.0.0.1]  # unicast discovery peers (added to multicast when it is on)
    max_participant_index: 32   # participants per host and domain reachable by unicast discovery
qos:
  profiles:
    frames:                     # a named profile; unspecified fields come from `base`
      base: observation         # a built-in (default, observation, action, ...) or earlier profile
      reliability: best_effort  # best_effort | reliable
      durability: volatile      # volatile | transient_local (transient/persistent: refused, no durability service)
      history: keep_last        # keep_last | keep_all
      depth: 1
      deadline: 50ms            # durations: ns, us, ms, s, min, or infinite
      lifespan: infinite
      liveliness: automatic     # automatic | manual_by_participant | manual_by_topic
      lease: 2s
      partitions: [lab/a]
      max_sample_bytes: 256KiB  # larger writes are refused with WriteStatus::TooLarge
  topics:
    observation: frames         # a profile name, or fields overriding the topic's default:
    chat: {depth: 16, history: keep_last, lifespan: 2s}
