#!/usr/bin/env bash
# A throw-away mosquitto for the VDA 5050 tests: loopback only, password file, ACL, optional TLS.
#
#   scripts/test-broker.sh run   DIR PORT [TLS_PORT]  write DIR/mosquitto.conf … and exec mosquitto
#   scripts/test-broker.sh start DIR [PORT]           the same in the background; prints the port
#   scripts/test-broker.sh stop  DIR                  stop what `start` started
#   scripts/test-broker.sh certs DIR                  a test CA and a server certificate (openssl)
#
# Users (password: NAME-secret): sitetwin (master control: writes order/instantActions, reads
# what vehicles send), vehicle (the reverse), observer (reads everything), intruder (reads
# state only: anything it publishes is dropped by the broker). Anonymous clients are refused.
# A TLS listener is added on TLS_PORT when DIR holds ca.crt, server.crt and server.key.
set -euo pipefail

mosquitto_bin() {
    command -v mosquitto 2>/dev/null || { [ -x /usr/sbin/mosquitto ] && echo /usr/sbin/mosquitto; } || {
        echo "test-broker: mosquitto is not installed (scripts/bootstrap.sh installs it)" >&2
        exit 1
    }
}

free_port() {
    python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()'
}

configure() {
    local dir=$1 port=$2 tls_port=${3:-}
    mkdir -p "$dir"
    : > "$dir/passwd"
    for user in sitetwin vehicle observer intruder; do
        mosquitto_passwd -b "$dir/passwd" "$user" "$user-secret" 2>/dev/null
    done
    cat > "$dir/acl" <<'EOF'
user sitetwin
topic write +/+/+/+/order
topic write +/+/+/+/instantActions
topic read +/+/+/+/state
topic read +/+/+/+/connection
topic read +/+/+/+/factsheet
topic read +/+/+/+/visualization

user vehicle
topic read +/+/+/+/order
topic read +/+/+/+/instantActions
topic write +/+/+/+/state
topic write +/+/+/+/connection
topic write +/+/+/+/factsheet
topic write +/+/+/+/visualization

user observer
topic read #

user intruder
topic read +/+/+/+/state
EOF
    cat > "$dir/mosquitto.conf" <<EOF
# written by scripts/test-broker.sh
user root
persistence false
allow_anonymous false
password_file $dir/passwd
acl_file $dir/acl
log_dest stderr
log_type error
log_type warning
connection_messages false
set_tcp_nodelay true
max_queued_messages 10000
listener $port 127.0.0.1
EOF
    if [ -n "$tls_port" ] && [ -f "$dir/ca.crt" ] && [ -f "$dir/server.crt" ] && [ -f "$dir/server.key" ]; then
        cat >> "$dir/mosquitto.conf" <<EOF
listener $tls_port 127.0.0.1
cafile $dir/ca.crt
certfile $dir/server.crt
keyfile $dir/server.key
EOF
    fi
}

certs() {
    local dir=$1
    mkdir -p "$dir"
    openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj "/CN=sitetwin test CA" \
        -keyout "$dir/ca.key" -out "$dir/ca.crt" 2>/dev/null
    openssl req -newkey rsa:2048 -nodes -subj "/CN=localhost" \
        -keyout "$dir/server.key" -out "$dir/server.csr" 2>/dev/null
    printf "subjectAltName=DNS:localhost,IP:127.0.0.1\n" > "$dir/san.ext"
    openssl x509 -req -in "$dir/server.csr" -CA "$dir/ca.crt" -CAkey "$dir/ca.key" \
        -CAcreateserial -days 2 -extfile "$dir/san.ext" -out "$dir/server.crt" 2>/dev/null
}

cmd=${1:-}
case "$cmd" in
    run)
        [ $# -ge 3 ] || { echo "usage: $0 run DIR PORT [TLS_PORT]" >&2; exit 2; }
        bin=$(mosquitto_bin)
        configure "$2" "$3" "${4:-}"
        exec "$bin" -c "$2/mosquitto.conf"
        ;;
    start)
        [ $# -ge 2 ] || { echo "usage: $0 start DIR [PORT]" >&2; exit 2; }
        bin=$(mosquitto_bin)
        port=${3:-$(free_port)}
        configure "$2" "$port"
        "$bin" -c "$2/mosquitto.conf" >"$2/mosquitto.log" 2>&1 &
        echo $! > "$2/mosquitto.pid"
        echo "$port"
        ;;
    stop)
        [ $# -ge 2 ] || { echo "usage: $0 stop DIR" >&2; exit 2; }
        if [ -f "$2/mosquitto.pid" ]; then
            kill "$(cat "$2/mosquitto.pid")" 2>/dev/null || true
            rm -f "$2/mosquitto.pid"
        fi
        ;;
    certs)
        [ $# -ge 2 ] || { echo "usage: $0 certs DIR" >&2; exit 2; }
        certs "$2"
        ;;
    *)
        sed -n '2,12p' "$0" >&2
        exit 2
        ;;
esac
