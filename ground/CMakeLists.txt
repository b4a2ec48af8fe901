# The ground station (issue 5): DDS subscriber, map decode for the browser, Civetweb HTTP/WebSocket.
