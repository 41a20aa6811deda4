<html>
  <head><title>Not a scene</title></head>
  <body><p>Oops, this is a web page.</p></body>
</html>
