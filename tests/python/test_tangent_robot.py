"""tools/python/tangent_robot.py: the robot link's messages byte for byte (the layout of
constraints/README.md#the-robot-link and robot_link.cpp), and its refusals."""
import os
import struct
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tools", "python"))
import tangent_robot as tr  # noqa: E402


class RequestLayout(unittest.TestCase):
    def test_every_field_in_place(self):
        q = np.linspace(-1, 1, 7)
        dq = np.linspace(0.5, -0.5, 7)
        data = tr.encode_request(12345, q, dq, 1.7e9 + 0.25, 1.7e9 + 0.125)
        self.assertEqual(len(data), 32 + 16 * 7)
        magic, dof, seq, ts, ta = struct.unpack_from("<4sIQdd", data, 0)
        self.assertEqual((magic, dof, seq, ts, ta), (b"TGQ1", 7, 12345, 1.7e9 + 0.25, 1.7e9 + 0.125))
        np.testing.assert_array_equal(np.frombuffer(data, "<f8", 7, 32), q)
        np.testing.assert_array_equal(np.frombuffer(data, "<f8", 7, 32 + 56), dq)

    def test_sizes_must_agree(self):
        with self.assertRaises(ValueError):
            tr.encode_request(1, np.zeros(7), np.zeros(6), 0, 0)


def reply(dof=7, status=4, stale=5, touching=((3, -1e-4), (8, -2e-4)), magic=b"TGA1"):
    head = struct.pack("<4sIQBBBBiddd", magic, dof, 99, status, stale, len(touching), 0, 42, -0.01, 0.6, 12.5)
    body = np.linspace(0.1, 0.7, dof).astype("<f8").tobytes()
    rows = b"".join(struct.pack("<iid", *t[:1], 0, t[1]) for t in touching)
    rows += b"".join(struct.pack("<iid", -1, 0, 0.0) for _ in range(16 - len(touching)))
    return head + body + rows + struct.pack("<i", 0)


class ReplyLayout(unittest.TestCase):
    def test_every_field_read(self):
        r = tr.decode_reply(reply(), 7)
        self.assertEqual(r.sequence, 99)
        self.assertEqual(r.status, "stale")
        self.assertEqual(r.stale_inputs, ["action", "perception"])
        self.assertEqual((r.k_max, r.k_max_row, r.perception_age_s, r.filter_time_s), (-0.01, 42, 0.6, 12.5))
        np.testing.assert_array_equal(r.dq_safe, np.linspace(0.1, 0.7, 7))
        self.assertEqual(r.touching, [(3, -1e-4), (8, -2e-4)])
        self.assertEqual(len(reply()), tr.reply_bytes(7))

    def test_refusals(self):
        for bad in (reply()[:-1], reply(magic=b"XXXX"), reply(status=9)):
            with self.assertRaises(tr.LinkError):
                tr.decode_reply(bad, 7)
        with self.assertRaises(tr.LinkError):
            tr.decode_reply(reply(dof=6), 7)
        with self.assertRaises(tr.LinkError):
            tr.parse_udp("tcp://127.0.0.1:5")


if __name__ == "__main__":
    unittest.main()
