"""The simulator's publish thread: order, bounded queue, errors kept for the producer."""
import threading
import time

import pytest

from turbo_rig.ros.publish_thread import PublishThread


def test_publishes_every_item_in_order_in_another_thread():
    seen, threads = [], set()

    def publish(item):
        seen.append(item)
        threads.add(threading.get_ident())

    pt = PublishThread(publish, depth=2)
    for k in range(200):
        pt.put(k)
    pt.drain()
    assert seen == list(range(200))
    assert threads and threading.get_ident() not in threads
    assert pt.items == 200
    assert pt.close(timeout=2.0)


def test_put_blocks_while_depth_items_wait():
    release = threading.Event()
    started = threading.Event()

    def publish(item):
        started.set()
        release.wait(5.0)

    pt = PublishThread(publish, depth=2)
    pt.put(0)                     # taken by the thread, which then blocks in publish
    assert started.wait(2.0)
    pt.put(1)
    pt.put(2)                     # the queue now holds depth = 2 items
    done = threading.Event()
    threading.Thread(target=lambda: (pt.put(3), done.set()), daemon=True).start()
    assert not done.wait(0.3)     # a third waiting item blocks the producer
    release.set()
    assert done.wait(2.0)
    pt.drain()
    assert pt.items == 4
    assert pt.close(timeout=2.0)


def test_a_publish_error_is_raised_in_the_producer_and_later_items_are_dropped():
    seen = []

    def publish(item):
        if item == 3:
            raise RuntimeError('publisher gone')
        seen.append(item)

    pt = PublishThread(publish, depth=1)
    with pytest.raises(RuntimeError, match='publisher gone'):
        for k in range(10):
            pt.put(k)
            time.sleep(0.005)
        pt.drain()
    assert seen == [0, 1, 2]
    with pytest.raises(RuntimeError, match='publisher gone'):
        pt.drain()                # kept: every later call says so
    assert pt.close(timeout=2.0)


def test_close_publishes_what_is_queued_first():
    seen = []
    pt = PublishThread(lambda item: (time.sleep(0.01), seen.append(item)), depth=4)
    for k in range(4):
        pt.put(k)
    assert pt.close(timeout=5.0)
    assert seen == [0, 1, 2, 3]
    assert pt.close(timeout=0.1)  # a second close is harmless


def test_depth_below_one_is_refused():
    with pytest.raises(ValueError, match='depth'):
        PublishThread(print, depth=0)
