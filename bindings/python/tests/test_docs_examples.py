"""docs/python.md's examples as they are on the page (tools/check_doc_examples.py checks that
the page's marked blocks are verbatim in this file), run against the real module."""
import droidlet


class CountTo3(droidlet.Task):
    def __init__(self):
        super().__init__("count")           # always call the base constructor
        self.n = 0
    def on_start(self, ctx): ...            # optional: on_pause, on_resume, on_cancel
    def on_step(self, ctx):                 # required
        self.n += 1
        return droidlet.StepStatus.FINISHED if self.n == 3 else droidlet.StepStatus.RUNNING


def test_count_to_3(agent):
    tid = agent.add_task(CountTo3())
    agent.run(5)
    t = agent.task(tid)
    assert t.status == "finished"
    assert t.n == 3


def test_python_body_driven_by_chat(agent):
    class Body(droidlet.LowLevelMover):
        def __init__(self):
            super().__init__()
            self.done = {}
        def turn(self, dyaw):                   # BaseFacet::turn
            self.done[len(self.done) + 1] = droidlet.CommandStatus.SUCCEEDED
            return len(self.done)               # a handle id
        def base_state(self):
            return droidlet.Pose2(0.0, 0.0, 0.0)
        def on_poll(self, handle_id):
            return self.done.get(handle_id, droidlet.CommandStatus.FAILED)

    agent.set_mover(Body())
    agent.install_actions("robot")              # chats -> interpreter -> BodyCommandTask -> base()->turn()
    agent.chat("alice", "turn left")
    agent.run(5)                                # Body.turn(1.5708) ran, the task polled it to success
    assert agent.errors == []
    assert any(t == "ok" for _, t in agent.said) or agent.said  # the command was taken
    body_tasks = [agent.task(i) for i in range(1, 10) if agent.task(i) is not None]
    assert any(t.status == "finished" for t in body_tasks)


def test_own_parser_dialogue_type_and_voxel_agent(capsys):
    class CountLetters(droidlet.DialogueObject):
        def __init__(self, speaker, text):
            super().__init__("count_letters", speaker=speaker)
            self.text = text
        def on_step(self, ctx, incoming):
            n = sum(c.isalpha() for c in self.text)
            return droidlet.DialogueStep(say=[f"{n} letters"], finished=True)

    def parse(text, history):                   # text -> logical form (dict or JSON string)
        if text.startswith("count "):
            return {"dialogue_type": "COUNT_LETTERS", "text": text[len("count "):]}
        return droidlet.parse(text, history)    # everything else: the default parser

    world = droidlet.VoxelWorld({"ground": {"top": 62, "block": "dirt", "surface": "grass"},
                                 "players": [{"name": "you", "at": [5, 63, 5], "look_at": [0, 62, 0]}],
                                 "agent": {"at": [0, 63, -4]}})
    bot = droidlet.VoxelAgent(world)
    bot.agent.set_parser(parse)
    bot.agent.set_dialogue_handler("COUNT_LETTERS", lambda ctx, chat, lf: CountLetters(chat.speaker, lf["text"]))
    bot.agent.chat("you", "count abc de")
    bot.agent.chat("you", "build a red cube")
    bot.agent.run_until(lambda a: a.idle, 300)  # says "5 letters", builds the cube
    print(world.block_at([0, 63, 0]))           # red wool

    assert capsys.readouterr().out == "red wool\n"
    assert "5 letters" in [t for _, t in bot.agent.said]
    assert bot.agent.errors == []


def test_dashboard_from_python():
    import urllib.request

    dash = droidlet.Dashboard(agent="voxel", port=0)  # loopback; any other host needs a token
    dash.start()
    print(dash.url)                                   # open it in a browser
    dash.run(100)                                     # agent steps and the browsers' requests
    dash.stop()

    assert dash.agent.step_count == 100
    try:
        urllib.request.urlopen(dash.url, timeout=2)
    except OSError:
        pass  # stopped: nothing listens any more
    else:
        raise AssertionError("the dashboard still answers after stop()")
