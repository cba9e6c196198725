#!/usr/bin/python3
"""Counts, in a Cyclone packet capture (pcap), the RTPS submessages protected by DDS Security
(SEC_POSTFIX, id 0x32) and those of them carrying receiver-specific MACs: the mark of origin
authentication (ENCRYPT_WITH_ORIGIN_AUTHENTICATION), where every reader gets a MAC of its own
so a reader holding the topic's key still cannot forge a sample for another. Prints
"packets P rtps R sec_postfix S receiver_macs M". Usage: rtps_origin_macs.py FILE.pcap"""
import struct
import sys

SEC_POSTFIX = 0x32


def submessages(msg):
    """(id, little_endian, body) of each submessage of an RTPS message."""
    at = 20  # "RTPS", version, vendor, guid prefix
    while at + 4 <= len(msg):
        sid, flags = msg[at], msg[at + 1]
        little = bool(flags & 1)
        (length,) = struct.unpack_from("<H" if little else ">H", msg, at + 2)
        body = msg[at + 4: at + 4 + length] if length else msg[at + 4:]
        yield sid, little, body
        if length == 0:
            return
        at += 4 + length


def main(path):
    data = open(path, "rb").read()
    magic = struct.unpack_from("<I", data, 0)[0]
    end = "<" if magic in (0xA1B2C3D4, 0xA1B23C4D) else ">"
    at, packets, rtps, postfix, macs = 24, 0, 0, 0, 0
    while at + 16 <= len(data):
        _, _, incl, _ = struct.unpack_from(end + "IIII", data, at)
        rec = data[at + 16: at + 16 + incl]
        at += 16 + incl
        packets += 1
        k = rec.find(b"RTPS")
        if k < 0:
            continue
        rtps += 1
        for sid, little, body in submessages(rec[k:]):
            if sid != SEC_POSTFIX or len(body) < 20:
                continue
            postfix += 1
            (n,) = struct.unpack_from(">I", body, 16)  # CryptoFooter: common_mac[16], then the MAC count (CDR, big endian)
            if 0 < n < 1024:
                macs += 1
    print(f"packets {packets} rtps {rtps} sec_postfix {postfix} receiver_macs {macs}")


if __name__ == "__main__":
    main(sys.argv[1])
