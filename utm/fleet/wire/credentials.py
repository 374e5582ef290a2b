"""A fleet's credentials: a certificate authority and one certificate per identity.

Every Zenoh session of a fleet speaks mutual TLS (docs/protocol.md, "Security"): it presents a
certificate signed by the fleet's CA and accepts only peers that present one too. The
certificate's common name (CN) is the identity the access-control rules are written for
(:func:`utm.fleet.wire.zenoh_config.acl_rules`):

- ``manager``: the traffic manager (router, route service, status);
- one per UAV, CN = the UAV id: may speak only as that UAV;
- ``observer``: read-only (subscribe, get), for dashboards, tests and ``utm run`` itself;
- one per Zenoh router run apart from the manager (``utm router``), named in ``fleet.json``:
  trusted like the manager, since it forwards everyone's messages;
- one per host (``agents/host.py``, ``utm run --uavs-per-process K``), a process that flies
  several UAVs, named in ``fleet.json`` with its UAVs: may speak only as those UAVs.

Layout of a credentials directory (``DIR/credentials`` of a run)::

    ca.pem                     the CA's certificate (public: every session's trust root)
    ca.key                     the CA's private key (only where more certificates may be
                               issued: ``utm serve``; a ``utm run`` deletes it once done)
    fleet.json                 the fleet name, its UAV ids and its routers' names (the ACL
                               rules are built from it)
    <name>.pem, <name>.key     each identity's certificate and private key (keys mode 0600)

Keys are ECDSA P-256, certificates valid for 30 days, with subject alternative names
``127.0.0.1``, ``::1``, ``localhost`` plus any given hosts (TLS checks the name of the host a
session connects to against them).
"""

from __future__ import annotations

import datetime
import ipaddress
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cryptography import x509
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

from utm.errors import FleetError
from utm.fleet.wire import protocol

MANAGER = "manager"
"""Common name of the traffic manager's certificate."""

OBSERVER = "observer"
"""Common name of the read-only observer's certificate."""

RESERVED = (MANAGER, OBSERVER)
"""Identities that no UAV may be named (a UAV called ``manager`` would get its rights)."""

CA_NAME = "ca"
MEMBERS_FILE = "fleet.json"
VALIDITY = datetime.timedelta(days=30)
LOOPBACK_HOSTS = ("127.0.0.1", "::1", "localhost")


@dataclass(frozen=True, slots=True)
class Identity:
    """Paths of one identity's files.

    Attributes
    ----------
    name : str
        Common name (``manager``, ``observer`` or a UAV id).
    ca, certificate, key : Path
        The fleet CA's certificate, this identity's certificate and private key (PEM).
    """

    name: str
    ca: Path
    certificate: Path
    key: Path


def identity(directory: Path, name: str) -> Identity:
    """The files of identity ``name`` in a credentials directory (not checked)."""
    return Identity(name, directory / f"{CA_NAME}.pem", directory / f"{name}.pem",
                    directory / f"{name}.key")  # fmt: skip


def load_identity(directory: Path, name: str) -> Identity:
    """:func:`identity`, checked: FleetError if a file is missing."""
    ident = identity(directory, name)
    for path in (ident.ca, ident.certificate, ident.key):
        if not path.is_file():
            raise FleetError(
                f"no credentials for {name!r}: {path} is missing (create them with "
                f"`utm credentials DIR --uav {name}` or let `utm run` do it)"
            )
    return ident


def _write(path: Path, data: bytes, private: bool) -> None:
    # Private keys are created 0600 from the start, never readable by others for a moment.
    flags = os.O_WRONLY | os.O_CREAT | os.O_TRUNC
    fd = os.open(path, flags, 0o600 if private else 0o644)
    with os.fdopen(fd, "wb") as f:
        f.write(data)


def _key() -> ec.EllipticCurvePrivateKey:
    return ec.generate_private_key(ec.SECP256R1())


def _key_pem(key: ec.EllipticCurvePrivateKey) -> bytes:
    return key.private_bytes(
        serialization.Encoding.PEM,
        serialization.PrivateFormat.PKCS8,
        serialization.NoEncryption(),
    )


def _alt_names(hosts: Iterable[str]) -> list[x509.GeneralName]:
    names: list[x509.GeneralName] = []
    for host in dict.fromkeys(hosts):  # keep order, no duplicates
        try:
            names.append(x509.IPAddress(ipaddress.ip_address(host)))
        except ValueError:
            names.append(x509.DNSName(host))
    return names


def _load_ca(directory: Path) -> tuple[x509.Certificate, ec.EllipticCurvePrivateKey]:
    ca_cert = x509.load_pem_x509_certificate((directory / f"{CA_NAME}.pem").read_bytes())
    ca_key = serialization.load_pem_private_key(
        (directory / f"{CA_NAME}.key").read_bytes(), password=None
    )
    if not isinstance(ca_key, ec.EllipticCurvePrivateKey):
        raise FleetError(f"{directory / (CA_NAME + '.key')}: not an ECDSA key")
    return ca_cert, ca_key


_CA_USAGE = x509.KeyUsage(
    digital_signature=True, key_cert_sign=True, crl_sign=True,
    content_commitment=False, key_encipherment=False, data_encipherment=False,
    key_agreement=False, encipher_only=False, decipher_only=False,
)  # fmt: skip
_BOTH_WAYS = x509.ExtendedKeyUsage(
    [ExtendedKeyUsageOID.SERVER_AUTH, ExtendedKeyUsageOID.CLIENT_AUTH]
)


def create_ca(directory: Path, fleet: str) -> None:
    """Create a new CA (``ca.pem``, ``ca.key``) in ``directory`` (created), replacing any."""
    directory.mkdir(parents=True, exist_ok=True)
    key = _key()
    name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, f"utm fleet {fleet} CA")])
    now = datetime.datetime.now(datetime.UTC)
    cert = (
        x509.CertificateBuilder()
        .subject_name(name)
        .issuer_name(name)
        .public_key(key.public_key())
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - datetime.timedelta(minutes=5))
        .not_valid_after(now + VALIDITY)
        .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
        .add_extension(_CA_USAGE, critical=True)
        .add_extension(x509.SubjectKeyIdentifier.from_public_key(key.public_key()), False)
        .sign(key, hashes.SHA256())
    )
    _write(directory / f"{CA_NAME}.key", _key_pem(key), private=True)
    _write(directory / f"{CA_NAME}.pem", cert.public_bytes(serialization.Encoding.PEM), False)


def issue(directory: Path, name: str, hosts: Sequence[str] = ()) -> Identity:
    """Issue (or re-issue) the certificate of identity ``name`` with the CA in ``directory``.

    Parameters
    ----------
    directory : Path
        A credentials directory holding ``ca.pem`` and ``ca.key``.
    name : str
        Common name: ``manager``, ``observer`` or a UAV id (a key chunk, docs/protocol.md).
    hosts : sequence of str
        Host names or addresses, besides the loopback ones, the certificate is valid for (a
        manager listening on another interface needs that interface's address).

    Returns
    -------
    Identity
    """
    protocol.check_name(name, "identity")
    try:
        ca_cert, ca_key = _load_ca(directory)
    except FileNotFoundError as error:
        raise FleetError(f"no fleet CA in {directory}: {error.filename} is missing") from None
    key = _key()
    now = datetime.datetime.now(datetime.UTC)
    cert = (
        x509.CertificateBuilder()
        .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, name)]))
        .issuer_name(ca_cert.subject)
        .public_key(key.public_key())
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - datetime.timedelta(minutes=5))
        .not_valid_after(now + VALIDITY)
        .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
        .add_extension(
            x509.SubjectAlternativeName(_alt_names([*LOOPBACK_HOSTS, *hosts])), critical=False
        )
        # Every session both listens and connects (peers link both ways).
        .add_extension(_BOTH_WAYS, critical=False)
        .add_extension(
            x509.AuthorityKeyIdentifier.from_issuer_public_key(ca_key.public_key()), False
        )
        .sign(ca_key, hashes.SHA256())
    )
    ident = identity(directory, name)
    _write(ident.key, _key_pem(key), private=True)
    _write(ident.certificate, cert.public_bytes(serialization.Encoding.PEM), private=False)
    return ident


def create_fleet(
    directory: Path,
    fleet: str,
    uavs: Sequence[str],
    hosts: Sequence[str] = (),
    *,
    keep_ca_key: bool = False,
    routers: Mapping[str, Sequence[str]] | None = None,
    uav_hosts: Mapping[str, Sequence[str]] | None = None,
) -> dict[str, Identity]:
    """Create a fleet's credentials: a new CA, the manager, the observer and every UAV.

    Parameters
    ----------
    directory : Path
        Where to write them (created; files of an earlier run are replaced).
    fleet : str
        Fleet name (in the CA's name only).
    uavs : sequence of str
        UAV ids; none may be ``manager`` or ``observer``.
    hosts : sequence of str
        Extra names or addresses the manager's certificate is valid for.
    keep_ca_key : bool
        Keep ``ca.key`` (to issue more certificates later); by default it is deleted, so
        that nobody can mint an identity of this fleet afterwards.
    routers : mapping of str to sequence of str, optional
        Routers run apart from the manager (``utm router``): name -> the hosts or addresses
        it listens on (its certificate must name them).
    uav_hosts : mapping of str to sequence of str, optional
        Host processes that fly several UAVs each: host name -> its UAV ids (each UAV in
        at most one host). A host's certificate may speak only as its UAVs.

    Returns
    -------
    dict
        Identity by name.

    Raises
    ------
    FleetError
        A UAV id is reserved or malformed, or the directory is not writable.
    """
    routers = dict(routers or {})
    for name in routers:
        if name in RESERVED:
            raise FleetError(f"a router may not be named {name!r}: that identity is reserved")
    for uav in uavs:
        if uav in RESERVED or uav in routers:
            raise FleetError(f"a UAV may not be named {uav!r}: that identity is reserved")
    groups = _checked_hosts(uav_hosts or {}, uavs, routers)
    try:
        create_ca(directory, fleet)
        made = {MANAGER: issue(directory, MANAGER, hosts), OBSERVER: issue(directory, OBSERVER)}
        for name, router_hosts in routers.items():
            made[name] = issue(directory, name, router_hosts)
        for uav in uavs:
            made[uav] = issue(directory, uav)
        for name in groups:
            made[name] = issue(directory, name)
        members: dict[str, Any] = {"fleet": fleet, "uavs": list(uavs), "routers": list(routers)}
        if groups:
            members["hosts"] = {name: list(group) for name, group in groups.items()}
        _write(directory / MEMBERS_FILE, (json.dumps(members) + "\n").encode(), private=False)
        if not keep_ca_key:
            (directory / f"{CA_NAME}.key").unlink()
    except OSError as error:
        raise FleetError(f"cannot write credentials to {directory}: {error}") from error
    return made


def members(directory: Path) -> tuple[str, tuple[str, ...]]:
    """The fleet name and UAV ids of a credentials directory (its ``fleet.json``).

    Raises
    ------
    FleetError
        The file is missing or malformed.
    """
    path, obj = _fleet_file(directory)
    try:
        fleet, uavs = obj["fleet"], obj["uavs"]
        if not isinstance(fleet, str) or not all(isinstance(u, str) for u in uavs):
            raise TypeError("not strings")
    except (KeyError, TypeError) as error:
        raise FleetError(f"{path}: malformed ({error})") from None
    return fleet, tuple(uavs)


def routers(directory: Path) -> tuple[str, ...]:
    """The names of the fleet's routers in a credentials directory (none in older ones).

    Raises
    ------
    FleetError
        ``fleet.json`` is missing or its ``routers`` entry is malformed.
    """
    path, obj = _fleet_file(directory)
    names = obj.get("routers", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise FleetError(f"{path}: malformed (routers: not a list of strings)")
    return tuple(names)


def _checked_hosts(
    uav_hosts: Mapping[str, Sequence[str]], uavs: Sequence[str], routers: Iterable[str]
) -> dict[str, tuple[str, ...]]:
    """``uav_hosts`` as tuples, or FleetError if a host name is taken or malformed, or a UAV
    is unknown or in two hosts."""
    known, taken = set(uavs), {*RESERVED, *routers, *uavs}
    owner: dict[str, str] = {}
    groups: dict[str, tuple[str, ...]] = {}
    for name, group in uav_hosts.items():
        protocol.check_name(name, "host name")
        if name in taken:
            raise FleetError(f"a host may not be named {name!r}: that identity is taken")
        if not group:
            raise FleetError(f"host {name!r} has no UAVs")
        for uav in group:
            if uav not in known:
                raise FleetError(f"host {name!r}: no UAV {uav!r} in the fleet")
            if uav in owner:
                raise FleetError(f"UAV {uav!r} is in two hosts, {owner[uav]!r} and {name!r}")
            owner[uav] = name
        groups[name] = tuple(group)
    return groups


def hosts(directory: Path) -> dict[str, tuple[str, ...]]:
    """The fleet's hosts in a credentials directory: host name -> its UAV ids (none in
    directories made without hosts).

    Raises
    ------
    FleetError
        ``fleet.json`` is missing or its ``hosts`` entry is malformed.
    """
    path, obj = _fleet_file(directory)
    groups = obj.get("hosts", {})
    ok = isinstance(groups, dict) and all(
        isinstance(g, list) and all(isinstance(u, str) for u in g) for g in groups.values()
    )
    if not ok:
        raise FleetError(f"{path}: malformed (hosts: not an object of lists of UAV ids)")
    return {str(name): tuple(group) for name, group in groups.items()}


def _fleet_file(directory: Path) -> tuple[Path, dict[str, Any]]:
    """``fleet.json`` of a credentials directory, read as a JSON object, and its path."""
    path = directory / MEMBERS_FILE
    try:
        obj = json.loads(path.read_text())
    except FileNotFoundError:
        raise FleetError(f"no fleet credentials in {directory}: {path} is missing") from None
    except ValueError as error:
        raise FleetError(f"{path}: malformed ({error})") from None
    if not isinstance(obj, dict):
        raise FleetError(f"{path}: malformed (not a JSON object)")
    return path, obj


def common_name(certificate: Path) -> str:
    """The CN of a PEM certificate."""
    cert = x509.load_pem_x509_certificate(certificate.read_bytes())
    values = cert.subject.get_attributes_for_oid(NameOID.COMMON_NAME)
    return str(values[0].value) if values else ""


__all__ = [
    "MANAGER",
    "OBSERVER",
    "RESERVED",
    "Identity",
    "common_name",
    "create_ca",
    "create_fleet",
    "hosts",
    "identity",
    "issue",
    "load_identity",
    "members",
    "routers",
]
