"""Whether a node's publishers and subscriptions are matched with the nodes a run needs, before it
starts: the graph (ros_discovery_info) and the matching (DDS discovery) arrive separately."""


def parse_start_wait_for(text: str, every_topic) -> list:
    """``start_wait_for`` ('mcap_recorder,muscle_model_learner@/vision/joint_states'), as the
    ``required`` of ``unmatched_subscriptions``: a bare node name must be subscribed to each topic of
    ``every_topic``, 'node@/topic' to that topic."""
    required = []
    for entry in filter(None, (item.strip() for item in text.split(','))):
        name, at, topic = entry.partition('@')
        if not name or (at and not topic.startswith('/')):
            raise ValueError(f"start_wait_for entry {entry!r} is neither 'node' nor 'node@/topic'")
        required.append((name, (topic,) if at else tuple(every_topic)))
    return required


def unmatched_subscriptions(node, publishers, required=()) -> str:
    """What keeps ``publishers`` from reaching their subscribers: topics with fewer matched readers than
    ``node``'s graph shows subscriptions ('topic (matched of known)'), and for each (name, topics) of
    ``required`` the topics on which ``node`` does not yet see that node subscribed ('topic: no <name>');
    '' when nothing. A node that starts a run on request checks this first: a subscriber not yet
    discovered, or discovered but not yet matched, would miss the first messages. The graph
    (ros_discovery_info) and the matching (DDS discovery) arrive separately, and a subscriber this node's
    graph does not show yet counts for neither side: a subscriber that must not miss a message is named in
    ``required``."""
    gaps = []
    published = {publisher.topic_name for publisher in publishers}
    for name, topics in required:
        for topic in topics:
            if topic not in published:
                gaps.append(f'{topic}: not published by {node.get_name()} (required for {name})')
            elif name not in {info.node_name for info in node.get_subscriptions_info_by_topic(topic)}:
                gaps.append(f'{topic}: no {name}')
    for publisher in publishers:
        known = node.count_subscribers(publisher.topic_name)
        matched = publisher.get_subscription_count()
        if matched < known:
            gaps.append(f'{publisher.topic_name} ({matched} of {known})')
    return ', '.join(gaps)


def unmatched_publishers(node, subscriptions_by_topic, expected) -> str:
    """The reader's side of ``unmatched_subscriptions``: for each (topic, publisher node) of ``expected``,
    'topic: no <node>' while ``node``'s graph does not show that publisher, and 'topic (matched of known)'
    while the best-matched of ``node``'s subscriptions on the topic has matched fewer publishers than the
    graph shows; '' when nothing. A recorder answers this before a run starts: a writer it has not matched
    sends it nothing, and a writer not yet in its graph counts for neither side."""
    gaps = []
    for topic, name in expected:
        if topic not in subscriptions_by_topic:
            gaps.append(f'{topic}: not subscribed')
        elif name not in {info.node_name for info in node.get_publishers_info_by_topic(topic)}:
            gaps.append(f'{topic}: no {name}')
    for topic in dict.fromkeys(t for t, _ in expected if t in subscriptions_by_topic):
        known = node.count_publishers(topic)
        matched = max(s.get_publisher_count() for s in subscriptions_by_topic[topic])
        if matched < known:
            gaps.append(f'{topic} ({matched} of {known})')
    return ', '.join(gaps)
