// What the page does while the WebAssembly module loads, for both builds: Trunk calls it
// (`data-initializer` in index.html), and web/build.sh's loader calls the same functions.
// The app hides #loading itself once its first frame is drawn; a module that cannot load is
// said in #error.
export default function measbotInitializer() {
  return {
    onStart: () => {},
    onProgress: () => {},
    onComplete: () => {},
    onSuccess: () => {},
    onFailure: (error) => {
      const el = document.getElementById('error');
      el.textContent = `measbot could not load its WebAssembly module: ${error}. Reload the page; your settings are in the link.`;
      el.hidden = false;
      document.getElementById('loading').hidden = true;
    },
  };
}
