// The page's one WebSocket to the server (docs/studio.md): JSON text frames with a `type`.
// Each tab is one session; a new socket is a new session with a new simulation, so the page
// does not reconnect by itself behind the user's back: it says the connection is gone and
// offers to start again.

export class Connection {
  constructor(handlers) {
    this.handlers = handlers; // { message(msg), open(), close(event) }
    this.socket = null;
  }

  open() {
    const scheme = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
    const socket = new WebSocket(`${scheme}//${window.location.host}/ws`);
    this.socket = socket;
    socket.addEventListener('open', () => this.handlers.open());
    socket.addEventListener('close', (event) => {
      if (this.socket === socket) this.socket = null;
      this.handlers.close(event);
    });
    socket.addEventListener('message', (event) => {
      let msg;
      try {
        msg = JSON.parse(event.data);
      } catch (err) {
        this.handlers.message({ type: 'error', message: `unreadable message from the server: ${err.message}` });
        return;
      }
      this.handlers.message(msg);
    });
  }

  get isOpen() {
    return this.socket !== null && this.socket.readyState === WebSocket.OPEN;
  }

  /** Sends one message; false when there is no open connection. */
  send(msg) {
    if (!this.isOpen) return false;
    this.socket.send(JSON.stringify(msg));
    return true;
  }
}
