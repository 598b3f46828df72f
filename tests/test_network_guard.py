import socket

import pytest

from tests.conftest import NetworkAccessError


def test_remote_connections_are_refused() -> None:
    with (
        pytest.raises(NetworkAccessError),
        socket.create_connection(("198.51.100.7", 80), timeout=1),
    ):
        pass


def test_remote_names_are_not_resolved() -> None:
    with pytest.raises(NetworkAccessError):
        socket.getaddrinfo("example.com", 443)


def test_loopback_is_allowed() -> None:
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    port = server.getsockname()[1]
    with socket.create_connection(("127.0.0.1", port), timeout=1):
        pass
    server.close()
