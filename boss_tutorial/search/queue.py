"""OPEN as a real priority queue: a binary heap with lazy deletion.

``heapq`` cannot change the key of an element in place, so an update pushes a new
entry and remembers the state's current key in ``key_of``. Entries whose key is no longer
the state's current key (or whose state was removed) are stale and are skipped when they
reach the top. Every operation is O(log n) amortised.

A two-component key ``[k1, k2]`` goes into the heap flat, as the entry ``(k1, k2, s)``:
it orders exactly as ``((k1, k2), s)`` would (key first, ties by state), but the heap
compares one tuple, not a tuple inside a tuple, which halves the cost of sifting (about
half of D* Lite's time was the heap's comparisons). Any other key (a number) is stored
as ``(key, s)``.
"""

from __future__ import annotations

import heapq
import math

_EMPTY_KEY = (math.inf, math.inf)
_ABSENT = object()  # the key of a state that is not queued (equal to no entry's key)


class PriorityQueue:
    """A min-priority queue of states keyed by comparable keys (numbers or tuples).

    Examples
    --------
    >>> q = PriorityQueue()
    >>> q.push("a", (3, 1)); q.push("b", (2, 5)); q.push("a", (1, 0))  # update a
    >>> q.top(), q.top_key(), len(q)
    ('a', (1, 0), 2)
    >>> q.remove("a"); q.pop()
    ('b', (2, 5))
    >>> len(q), q.top_key()
    (0, (inf, inf))
    """

    __slots__ = ("_heap", "key_of")

    def __init__(self):
        self._heap: list = []
        #: the current key of every state in the queue
        self.key_of: dict = {}

    def __len__(self) -> int:
        return len(self.key_of)

    def __contains__(self, s) -> bool:
        return s in self.key_of

    def __iter__(self):
        return iter(list(self.key_of))

    def push(self, s, key) -> None:
        """Insert ``s`` with ``key``, or change its key if it is already queued.

        When the top entry is ``s``'s own (D* Lite re-keying the state it just looked at,
        the paper's ``U.Update(u, k_new)``), ``heapreplace`` puts the new entry in its
        place in one sift, instead of leaving it behind to be popped as stale.

        Examples
        --------
        >>> q = PriorityQueue(); q.push("a", (1, 0)); q.push("b", (2, 0))
        >>> q.push("a", (3, 0)); q.peek(), len(q._heap)
        (((2, 0), 'b'), 2)
        """
        self.key_of[s] = key
        heap = self._heap
        entry = key + (s,) if type(key) is tuple else (key, s)
        if heap and heap[0][-1] == s:  # (the old entry is stale now)
            heapq.heapreplace(heap, entry)
        else:
            heapq.heappush(heap, entry)

    def remove(self, s) -> None:
        """Remove ``s`` if it is queued (its heap entry becomes stale, and is popped at
        once when it is the top one: D* Lite and AD* remove the state they just looked at)."""
        if self.key_of.pop(s, _ABSENT) is not _ABSENT:
            heap = self._heap
            if heap[0][-1] == s:
                heapq.heappop(heap)

    def peek(self) -> tuple:
        """``(top_key(), top())`` with one look at the heap; ``((inf, inf), None)`` when
        empty. Stale entries at the top are popped on the way (lazy deletion).

        Examples
        --------
        >>> q = PriorityQueue(); q.push("a", (2, 0)); q.push("b", (1, 0)); q.remove("b")
        >>> q.peek(), PriorityQueue().peek()
        (((2, 0), 'a'), ((inf, inf), None))
        """
        heap, key_of = self._heap, self.key_of
        while heap:
            entry = heap[0]
            s = entry[-1]
            key = key_of.get(s, _ABSENT)
            if key == (entry[:-1] if type(key) is tuple else entry[0]):  # s's current key
                return key, s
            heapq.heappop(heap)
        return _EMPTY_KEY, None

    def top(self):
        """The state with the smallest key (``KeyError`` when empty)."""
        s = self.peek()[1]
        if not self._heap:  # (peek leaves an entry on the heap exactly when one is valid)
            raise KeyError("top() of an empty priority queue")
        return s

    def top_key(self):
        """The smallest key, or ``(inf, inf)`` when the queue is empty."""
        return self.peek()[0]

    def pop(self):
        """Remove and return ``(state, key)`` with the smallest key."""
        key, s = self.peek()
        if not self._heap:
            raise KeyError("pop() from an empty priority queue")
        heapq.heappop(self._heap)
        del self.key_of[s]
        return s, key

    def items(self) -> list:
        """``(state, key)`` pairs sorted by key: the OPEN list as a table."""
        return sorted(self.key_of.items(), key=lambda item: item[1])

    def clear(self) -> None:
        self._heap.clear()
        self.key_of.clear()

    def rebuild(self, key_fn) -> None:
        """Re-key every queued state with ``key_fn(state)`` (eager re-keying, as in AD*)."""
        self.key_of = {s: key_fn(s) for s in self.key_of}
        self._heap = [k + (s,) if type(k) is tuple else (k, s) for s, k in self.key_of.items()]
        heapq.heapify(self._heap)
