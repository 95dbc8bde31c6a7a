"""rftaxis.read_rssi: the per-frame table of `rftaxis rssi --pcap FILE --csv`, as columns."""

import csv
import io
import math

import numpy as np
import pytest

import rftaxis


def cli_rows(cli, *args):
    return list(csv.DictReader(io.StringIO(cli.run("rssi", *args, "--csv").stdout)))


def antennas_text(chains):
    return ";".join(f"{'?' if a is None else a}:{v:g}" for a, v in chains)


@pytest.mark.parametrize("capture", ["aircrack_test1.pcap", "aircrack_test1_converted.pcapng",
                                     "tcpdump_ieee802.11_exthdr.pcap"])
def test_frames_equal_the_cli_csv(cli, shared_dir, capture):
    pcap = shared_dir / "data" / "captures" / capture
    want = cli_rows(cli, "--pcap", pcap)
    got = rftaxis.read_rssi(pcap, frame=False)
    assert len(want) > 0 and len(got["frame"]) == len(want)
    assert got["frame"].dtype == np.uint64 and got["signal_dbm"].dtype == np.float64 and got["bad_fcs"].dtype == bool
    for i, row in enumerate(want):
        assert int(got["frame"][i]) == int(row["frame"])
        assert abs(got["time_s"][i] - float(row["time_s"])) <= 5e-7  # CLI: 6 decimals
        assert got["ta"][i] == row["ta"] and got["sa"][i] == row["sa"]
        for k in ("signal_dbm", "noise_dbm", "frequency_mhz"):
            v = got[k][i]
            assert (math.isnan(v) and row[k] == "") or v == float(row[k]), k
        assert antennas_text(got["antenna_signals_dbm"][i]) == row["antenna_signals_dbm"]
        assert int(got["bad_fcs"][i]) == int(row["bad_fcs"])


def test_transmitter_filter_and_all(cli, shared_dir):
    pcap = shared_dir / "data" / "captures" / "aircrack_test1.pcap"
    ta = "28:10:7b:94:bb:29"
    got = rftaxis.read_rssi(pcap, ta=ta, frame=False)
    assert len(got["ta"]) == len(cli_rows(cli, "--pcap", pcap, "--ta", ta)) > 0
    assert set(got["ta"].tolist()) == {ta}
    everything = rftaxis.read_rssi(pcap, all=True, frame=False)
    assert len(everything["frame"]) == len(cli_rows(cli, "--pcap", pcap, "--all"))
    assert np.isnan(everything["signal_dbm"]).any()  # frames without a dBm signal are kept


def test_bad_input(tmp_path, shared_dir):
    with pytest.raises(rftaxis.ConfigError) as e:
        rftaxis.read_rssi(shared_dir / "data" / "captures" / "aircrack_test1.pcap", ta="not-a-mac")
    assert e.value.key == "ta" and "not-a-mac" in str(e.value)
    junk = tmp_path / "junk.pcap"
    junk.write_bytes(b"\x00" * 40)
    with pytest.raises(rftaxis.CaptureError) as e:
        rftaxis.read_rssi(junk)
    assert isinstance(e.value, rftaxis.Error) and e.value.byte_offset >= 0
    with pytest.raises(rftaxis.CaptureError):
        rftaxis.read_rssi(tmp_path / "missing.pcap")
