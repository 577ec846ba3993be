// The app is built into one folder that `umbra serve` serves under /app/ (tools/serve/src/static_app.cpp):
// relative URLs (base './'), so the same files work from any prefix; no CDN, everything bundled.
// UMBRA_WEB_OUT names that folder (the CMake build sets it to <build>/share/umbra/web); default dist/.
import { defineConfig } from 'vite';
import { fileURLToPath } from 'node:url';

const examples = fileURLToPath(new URL('../../examples', import.meta.url));

export default defineConfig({
  base: './',
  // The examples (../../examples) are bundled into the app: the build reads them from the repository.
  server: { fs: { allow: ['.', examples] } },
  build: {
    outDir: process.env.UMBRA_WEB_OUT || 'dist',
    emptyOutDir: true,
    chunkSizeWarningLimit: 1500,
    assetsInlineLimit: 0,
    reportCompressedSize: false,
  },
});
