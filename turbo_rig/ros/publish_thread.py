"""A worker thread that publishes a producer's results in order (no rclpy here).

The simulator integrates chunk k+1 while this thread publishes chunk k: the compiled
integrator releases the GIL, so the two overlap on two cores. At most ``depth`` results wait;
``put`` blocks beyond that, so a slow publisher holds the producer instead of piling up
memory. An exception in ``publish`` is kept and raised by the next ``put`` or ``drain`` in the
producer's thread, where the node reports it; the results after it are not published.
"""
import queue
import threading
import time

_CLOSE = object()


class PublishThread:
    """Calls ``publish(item)`` for every ``put(item)``, in order, in its own thread."""

    def __init__(self, publish, depth=2, name='publish'):
        if depth < 1:
            raise ValueError('depth must be >= 1')
        self._publish = publish
        self._queue = queue.Queue(maxsize=depth)
        self.error = None            # the first exception raised by publish
        self.busy_s = 0.0            # wall seconds spent in publish
        self.items = 0               # items published
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def _run(self):
        while True:
            item = self._queue.get()
            try:
                if item is _CLOSE:
                    return
                if self.error is None:
                    w = time.monotonic()
                    self._publish(item)
                    self.busy_s += time.monotonic() - w
                    self.items += 1
            except BaseException as exc:   # kept for the producer: never lost
                self.error = exc
            finally:
                self._queue.task_done()

    def _raise(self):
        if self.error is not None:
            raise self.error

    def put(self, item):
        """Queue ``item`` (blocks while ``depth`` items wait); raises a kept publish error."""
        self._raise()
        self._queue.put(item)

    def drain(self):
        """Wait until everything queued is published; raises a kept publish error."""
        self._queue.join()
        self._raise()

    def close(self, timeout=10.0):
        """Publish what is queued, then end the thread (waits at most ``timeout`` s).

        Returns True when the thread ended.
        """
        if self._thread.is_alive():
            try:
                self._queue.put(_CLOSE, timeout=timeout)
            except queue.Full:
                return False
            self._thread.join(timeout)
        return not self._thread.is_alive()
