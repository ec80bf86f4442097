"""TLS to the broker: a mosquitto that wants a client certificate, on loopback, with a
throw-away CA made here by the ``openssl`` CLI; the adapter and the emulator process connect
over mqtts, and a wrong CA, a host name mismatch or no client certificate are refused."""

from __future__ import annotations

import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from sitetwin.bench.mqtt_procs import BenchProcessError, free_port, wait_port
from sitetwin.errors import InputError
from sitetwin.fleet.adapter import TaskFinishedReport, TaskOrder
from sitetwin.fleet.vda5050.adapter import VdaAdapter
from sitetwin.fleet.vda5050.broker import BrokerSettings, TlsSettings, url_with_tls
from sitetwin.fleet.vda5050.link import BrokerError
from sitetwin.fleet.vda5050.settings import VdaSettings
from vda5050.bus import (
    Proc,
    collect,
    mosquitto_path,
    new_interface,
    run,
    write_fleet,
)

SPEED = 360.0


def _openssl(*args: str) -> None:
    subprocess.run(["openssl", *args], check=True, capture_output=True)


def _ca(d: Path, name: str) -> None:
    _openssl(
        *("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2"),
        *(
            "-subj",
            f"/CN={name}",
            "-keyout",
            str(d / f"{name}.key"),
            "-out",
            str(d / f"{name}.crt"),
        ),
    )


def _signed(d: Path, name: str, ca: str, cn: str, ext: str | None = None) -> None:
    _openssl(
        *("req", "-newkey", "rsa:2048", "-nodes", "-subj", f"/CN={cn}"),
        *("-keyout", str(d / f"{name}.key"), "-out", str(d / f"{name}.csr")),
    )
    args = ["x509", "-req", "-in", str(d / f"{name}.csr"), "-CA", str(d / f"{ca}.crt")]
    args += ["-CAkey", str(d / f"{ca}.key"), "-CAcreateserial", "-days", "2"]
    if ext is not None:
        (d / f"{name}.ext").write_text(ext + "\n")
        args += ["-extfile", str(d / f"{name}.ext")]
    _openssl(*args, "-out", str(d / f"{name}.crt"))


class TlsBroker:
    """mosquitto with one TLS listener that requires a client certificate of ``ca``; its
    server certificate names ``broker.invalid``, not 127.0.0.1 (so the host name check fails
    unless ``insecure``)."""

    def __init__(self, d: Path) -> None:
        self.dir = d
        _ca(d, "ca")
        _ca(d, "other-ca")
        _signed(d, "server", "ca", "broker.invalid", "subjectAltName=DNS:broker.invalid")
        _signed(d, "client", "ca", "sitetwin-client")
        self.port = free_port()
        conf = d / "mosquitto.conf"
        conf.write_text(
            "\n".join(
                [
                    "user root",  # as scripts/test-broker.sh: read the files as we wrote them
                    "persistence false",
                    "log_dest stderr",
                    f"listener {self.port} 127.0.0.1",
                    "allow_anonymous true",
                    "require_certificate true",
                    "use_identity_as_username true",
                    f"cafile {d / 'ca.crt'}",
                    f"certfile {d / 'server.crt'}",
                    f"keyfile {d / 'server.key'}",
                    "",
                ]
            )
        )
        with (d / "mosquitto.log").open("ab") as log:
            self.process = subprocess.Popen(
                [mosquitto_path(), "-c", str(conf)], stdout=log, stderr=subprocess.STDOUT
            )
        try:
            wait_port(self.port, proc=self.process)
        except BenchProcessError:
            self.stop()
            raise AssertionError((d / "mosquitto.log").read_text()) from None

    @property
    def url(self) -> str:
        return f"mqtts://127.0.0.1:{self.port}"

    def tls(self, **changes: object) -> TlsSettings:
        d = self.dir
        good = {
            "ca_file": d / "ca.crt",
            "cert_file": d / "client.crt",
            "key_file": d / "client.key",
        }
        return TlsSettings.model_validate({**good, "insecure": True, **changes})

    def stop(self) -> None:
        self.process.terminate()
        self.process.wait(10)


@pytest.fixture(scope="module")
def tls_broker(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TlsBroker]:
    b = TlsBroker(tmp_path_factory.mktemp("mosquitto-tls"))
    try:
        yield b
    finally:
        b.stop()


async def _connect(broker: BrokerSettings, tmp: Path) -> None:
    fleet = write_fleet(tmp / "f.yaml", new_interface(), {"R9": {"count": 1}})
    adapter = VdaAdapter(VdaSettings(broker=broker, fleet=fleet, connect_timeout_s=3))
    try:
        await adapter.connect()
    finally:
        await adapter.close()


def test_adapter_and_emulator_work_over_mqtts_with_a_client_certificate(
    tls_broker: TlsBroker, tmp_path: Path
) -> None:
    interface = new_interface()
    path = tmp_path / "fleet.yaml"
    fleet = write_fleet(path, interface, {"R3": {"count": 1}}, locations={"T1": [4, 0]})
    epoch = time.time()
    url = url_with_tls(tls_broker.url, tls_broker.tls())  # the files as the URL's query
    emulator = Proc(
        [
            *(sys.executable, "-m", "sitetwin.fleet.vda5050.emulator", "--broker", url),
            *("--fleet", str(path), "--speed", f"{SPEED:g}", "--epoch", str(epoch)),
            *("--state-every", "1", "--noise", "0"),
        ]
    )
    try:
        emulator.wait_for_line('"emulator": "ready"')
        settings = VdaSettings(
            broker=BrokerSettings.from_url(url), fleet=fleet, speed=SPEED, epoch=epoch
        )
        assert settings.broker.tls == tls_broker.tls()

        async def go() -> None:
            adapter = VdaAdapter(settings)
            try:
                await adapter.connect()
                order = TaskOrder(order_id="T1#1", task="T1", robots=("R3-1",), duration_hours=0.05)
                await adapter.dispatch(order)
                got = await collect(adapter, lambda r: isinstance(r, TaskFinishedReport), 30)
                assert [r.kind for r in got].count("task_started") == 1
            finally:
                await adapter.close()

        run(go())
    finally:
        assert emulator.stop() == 0, "\n".join(emulator.output)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (
            {"ca_file": "other-ca.crt"},
            "(self-signed certificate in certificate chain); check ca_file",
        ),
        ({"insecure": False}, "not valid for '127.0.0.1'); connect by a name"),
    ],
)
def test_a_broker_we_cannot_trust_is_a_clear_error_at_once(
    tls_broker: TlsBroker, tmp_path: Path, changes: dict[str, object], message: str
) -> None:
    if "ca_file" in changes:
        changes = {"ca_file": tls_broker.dir / str(changes["ca_file"])}
    broker = BrokerSettings.from_url(tls_broker.url, tls=tls_broker.tls(**changes))
    began = time.monotonic()
    with pytest.raises(BrokerError, match=r"cannot connect.*: TLS: the broker's certificate") as e:
        run(_connect(broker, tmp_path))
    assert message in str(e.value)
    assert time.monotonic() - began < 2.5  # refused, not waited out (connect_timeout_s is 3)


def test_without_a_client_certificate_the_broker_refuses_us(
    tls_broker: TlsBroker, tmp_path: Path
) -> None:
    broker = BrokerSettings.from_url(
        tls_broker.url, tls=tls_broker.tls(cert_file=None, key_file=None)
    )
    began = time.monotonic()
    with pytest.raises(BrokerError, match=r"127\.0\.0\.1:[0-9]+: TLS: the broker wants a"):
        run(_connect(broker, tmp_path))
    assert time.monotonic() - began < 2.5


def test_tls_options_in_urls_and_their_errors(tmp_path: Path) -> None:
    ca = tmp_path / "ca.pem"
    ca.write_text("x")
    tls = TlsSettings(ca_file=ca, insecure=True)
    url = url_with_tls("mqtts://u@h:8884", tls)
    assert url == f"mqtts://u@h:8884?ca_file={str(ca).replace('/', '%2F')}&tls_insecure=1"
    back = BrokerSettings.from_url(url)
    assert (back.host, back.port, back.username, back.tls) == ("h", 8884, "u", tls)
    assert back.url == "mqtts://h:8884"  # for logs: no query, no credentials
    env = {"SITETWIN_MQTT_CA_FILE": str(ca), "SITETWIN_MQTT_PASSWORD": "pw"}
    served = BrokerSettings.for_service("mqtts://u@h", env)
    assert served.tls == TlsSettings(ca_file=ca) and served.username == "u"
    assert served.password is not None and served.password.get_secret_value() == "pw"
    assert BrokerSettings.for_service(url, env).tls == tls  # the URL's own win
    for bad, words in [
        (f"mqtt://h?ca_file={ca}", "TLS options need an mqtts:// URL"),
        ("mqtts://h?cafile=x", "unknown or bad query parameter cafile='x'"),
        ("mqtts://h?tls_insecure=maybe", "tls_insecure='maybe'"),
        (f"mqtts://h?ca_file={tmp_path}/none.pem", "none.pem': no such file"),
        (f"mqtts://h?key_file={ca}", "a client key needs its certificate"),
    ]:
        with pytest.raises(InputError, match=words):
            BrokerSettings.from_url(bad)
    with pytest.raises(BrokerError, match="cannot load the TLS files"):
        run(_connect(BrokerSettings.from_url("mqtts://127.0.0.1:1", tls=tls), tmp_path))
