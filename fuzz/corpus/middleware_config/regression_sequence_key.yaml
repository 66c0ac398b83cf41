transport:
  vendor: fastdds
  domain: 12
  network: {&nterfaces: [127.0.0.1], multicast: false, initial_peers: [127.0.0.1, "localhost"], max_participant_index: 40}
qos:
  topics:
    observation: {reliabilitÃ: reliable, durability: transieét_local, historyð: keep_all, deadline: 100us, lease: infinite}
    instruction: {liveliness: manual_by_topic, lease: 1.5s, partithons: ["a/%", b]}
    status: {max_sAmple_bytes: 1MiB, lifespan: 3min}
