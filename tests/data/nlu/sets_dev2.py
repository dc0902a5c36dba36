"""The second dev split (issue 15): new human-style sentences of the kinds people use and the
templates do not, written for this split alone; free to study (it is not the frozen set)."""
from make_sets import *  # noqa: F401,F403


def near(ref):
    return nearest({"reference_object": ref})


def far(ref):
    """The first by distance from `ref`, largest first (farthest)."""
    return {"ordinal": "FIRST", "polarity": "MAX",
            "quantity": {"attribute": {"linear_extent": {"source": {"reference_object": ref}}}}}


def exists(**kw):
    """An existence question ("is there a X", "do you see a X"): the matching memories."""
    f = F(**kw)
    f["output"] = "MEMORY"
    return ask(f)


E, M, H = "easy", "medium", "hard"
RB, VX = "robot", "voxel"
COREF = {"contains_coreference": "yes"}
# Project conventions these records follow (see README): "fill that hole" is the pointing alone
# (the scenarios' form), "block", "thing", "object" describe rather than name, and "find the cat"
# (a mob) is going to it, as droidlet's data writes it.

DEV2 = [
    # plain commands
    ("go to the garage", cmd(move(L(R(name="garage")))), E, RB),
    ("walk over to the sink", cmd(move(L(R(name="sink")))), E, RB),
    ("move three steps back", cmd(move(L(d="BACK", steps="three"))), E, RB),
    ("come here", cmd(move(HERE)), E, RB),
    ("build a green tower", cmd(build(schem(name="tower", colour="green"))), E, VX),
    ("make a big wall", cmd(build(schem(name="wall", size="big"))), E, VX),
    ("destroy the shed", cmd(destroy(R(name="shed"))), E, VX),
    ("dig a hole over there", cmd(dig(schem(name="hole"), HERE)), E, VX),
    ("fill the ditch", cmd(fill(R(name="ditch"))), E, VX),
    ("follow the dog", cmd(follow(R(name="dog"))), E, RB),
    ("look at the clock", cmd(look(R(name="clock"))), E, RB),
    ("point to the fridge", cmd(point(R(name="fridge"))), E, RB),
    ("bring me the cup", cmd(get(R(name="cup"), ME)), E, RB),
    ("spawn three pigs", cmd(spawn(R(name="pigs", count="three"))), E, VX),
    ("copy that tower", cmd(copy(R(name="tower", coref=True))), E, VX),
    ("turn right", cmd(turn("-90")), E, RB),
    ("drop it", cmd(drop()), E, RB),
    ("find the keys", cmd(scout(R(name="keys"))), E, RB),
    # verbs and phrasal verbs outside a template vocabulary
    ("scurry over to the fridge", cmd(move(L(R(name="fridge")))), H, RB),
    ("head to the kitchen", cmd(move(L(R(name="kitchen")))), M, RB),
    ("hurry over to the front door", cmd(move(L(R(name="front door")))), M, RB),
    ("stroll to the garden", cmd(move(L(R(name="garden")))), M, RB),
    ("wander over to the couch", cmd(move(L(R(name="couch")))), M, RB),
    ("trot over here", cmd(move(HERE)), H, RB),
    ("knock down the wall", cmd(destroy(R(name="wall"))), M, VX),
    ("flatten the hut", cmd(destroy(R(name="hut"))), M, VX),
    ("wreck that tower", cmd(destroy(R(name="tower", coref=True))), M, VX),
    ("level the castle", cmd(destroy(R(name="castle"))), H, VX),
    ("take down the fence", cmd(destroy(R(name="fence"))), M, VX),
    ("assemble a small tower", cmd(build(schem(name="tower", size="small"))), M, VX),
    ("put together a bridge", cmd(build(schem(name="bridge"))), M, VX),
    ("raise a stone wall", cmd(build(schem(name="wall", block="stone"))), H, VX),
    ("set up a fence here", cmd(build(schem(name="fence"), HERE)), H, VX),
    ("scoop out a hole", cmd(dig(schem(name="hole"))), H, VX),
    ("burrow a tunnel", cmd(dig(schem(name="tunnel"))), M, VX),
    ("plug that hole", cmd(fill(R(coref=True))), H, VX),
    ("trail the cat", cmd(follow(R(name="cat"))), H, RB),
    ("tail me", cmd(follow(ME)), H, RB),
    ("gaze at the painting", cmd(look(R(name="painting"))), M, RB),
    ("stare at the door", cmd(look(R(name="door"))), M, RB),
    ("hunt for my glasses", cmd(scout(R(name="glasses"))), H, RB),
    ("search for the remote", cmd(scout(R(name="remote"))), M, RB),
    ("retrieve the mug", cmd(get(R(name="mug"))), M, RB),
    ("hand me the pen", cmd(get(R(name="pen"), ME)), M, RB),
    ("clone the house", cmd(copy(R(name="house"))), H, VX),
    ("replicate the red cube", cmd(copy(R(name="cube", colour="red"))), H, VX),
    # indirect requests
    ("i'd want you to dig a hole", cmd(dig(schem(name="hole"))), H, VX),
    ("i'd love a red tower", cmd(build(schem(name="tower", colour="red"))), H, VX),
    ("it would be nice if you went to the kitchen", cmd(move(L(R(name="kitchen")))), H, RB),
    ("i need you to follow me", cmd(follow(ME)), M, RB),
    ("you should go to the bathroom", cmd(move(L(R(name="bathroom")))), M, RB),
    ("why don't you come here", cmd(move(HERE)), H, RB),
    ("do you think you could bring me the towel", cmd(get(R(name="towel"), ME)), H, RB),
    ("i want you to tear down the shed", cmd(destroy(R(name="shed"))), M, VX),
    ("can you please build a wall", cmd(build(schem(name="wall"))), E, VX),
    ("would you go to the window", cmd(move(L(R(name="window")))), M, RB),
    ("i'd like you to fill the hole", cmd(fill(R(name="hole"))), M, VX),
    ("would you be so kind as to fetch the newspaper", cmd(get(R(name="newspaper"))), H, RB),
    ("please could you destroy the bridge", cmd(destroy(R(name="bridge"))), M, VX),
    ("i would appreciate it if you dug a hole here", cmd(dig(schem(name="hole"), HERE)), H, VX),
    # addressed by name
    ("robbie, go to the door", cmd(move(L(R(name="door")))), M, RB),
    ("hey assistant, build a cube", cmd(build(schem(name="cube"))), M, VX),
    ("bot, follow me", cmd(follow(ME)), M, RB),
    ("ok robot, come here", cmd(move(HERE)), M, RB),
    ("hey robot, stop", cmd(ctl("STOP")), M, RB),
    ("jarvis, look at the tv", cmd(look(R(name="tv"))), H, RB),
    ("buddy, fill that hole", cmd(fill(R(coref=True))), H, VX),
    ("hey there, dig a hole", cmd(dig(schem(name="hole"))), M, VX),
    # hedges and reasons after the command
    ("go to the sink, i spilled some water", cmd(move(L(R(name="sink")))), H, RB),
    ("move a little to the left", cmd(move(L(d="LEFT"))), M, RB),
    ("build a wall there, it's windy", cmd(build(schem(name="wall"), HERE)), H, VX),
    ("destroy the hut, nobody uses it anymore", cmd(destroy(R(name="hut"))), H, VX),
    ("go to the kitchen if you don't mind", cmd(move(L(R(name="kitchen")))), H, RB),
    ("follow me, we are going outside", cmd(follow(ME)), H, RB),
    ("dig a hole here, not too deep", cmd(dig(schem(name="hole"), HERE)), H, VX),
    ("come here right now", cmd(move(HERE)), M, RB),
    ("build a cube here please, thanks a lot", cmd(build(schem(name="cube"), HERE)), M, VX),
    ("fill the hole, someone might fall in", cmd(fill(R(name="hole"))), H, VX),
    ("bring me the book, i want to read", cmd(get(R(name="book"), ME)), H, RB),
    ("remove the tree because it blocks the view", cmd(destroy(R(name="tree"))), H, VX),
    # relative clauses
    ("go to the chair that's next to the window", cmd(move(L(R(name="chair", loc=L(R(name="window"), "NEAR"))))), H, RB),
    ("destroy the block that is behind the house", cmd(destroy(R(loc=L(R(name="house"), "BACK")))), H, VX),
    ("look at the lamp which is next to the couch", cmd(look(R(name="lamp", loc=L(R(name="couch"), "NEAR")))), H, RB),
    ("fill the hole that's in front of the house", cmd(fill(R(name="hole", loc=L(R(name="house"), "FRONT")))), H, VX),
    ("copy the tower that is next to the tree", cmd(copy(R(name="tower", loc=L(R(name="tree"), "NEAR")))), H, VX),
    ("bring me the cup that is next to the sink", cmd(get(R(name="cup", loc=L(R(name="sink"), "NEAR")), ME)), H, RB),
    # superlatives with a source
    ("go to the chair closest to the window", cmd(move(L(R(name="chair", argval=near(R(name="window")))))), H, RB),
    ("destroy the tree nearest to the house", cmd(destroy(R(name="tree", argval=near(R(name="house"))))), H, VX),
    ("look at the box closest to me", cmd(look(R(name="box", argval=near(ME)))), H, RB),
    ("fill the hole that is nearest the tower", cmd(fill(R(name="hole", argval=near(R(name="tower"))))), H, VX),
    ("bring me the apple that's closest to you", cmd(get(R(name="apple", argval=near(YOU)), ME)), H, RB),
    ("destroy the tower farthest from me", cmd(destroy(R(name="tower", argval=far(ME)))), H, VX),
    # partitives
    ("destroy three of the trees", cmd(destroy(R(name="trees", count="three"))), M, VX),
    ("fill two of the holes", cmd(fill(R(name="holes", count="two"))), M, VX),
    ("copy one of the houses", cmd(copy(R(name="houses", count="one"))), H, VX),
    ("remove two of the blue cubes", cmd(destroy(R(name="cubes", colour="blue", count="two"))), H, VX),
    # go V X
    ("go fetch the newspaper", cmd(get(R(name="newspaper"))), M, RB),
    ("go look at the oven", cmd(look(R(name="oven"))), M, RB),
    ("go and destroy the wall", cmd(destroy(R(name="wall"))), M, VX),
    ("go dig a hole there", cmd(dig(schem(name="hole"), HERE)), M, VX),
    ("go find the cat", cmd(move(L(R(name="cat")))), M, RB),
    ("go build a house", cmd(build(schem(name="house"))), M, VX),
    # questions about memory
    ("where is the cat", where("cat"), E, RB),
    ("where are my shoes", where("shoes"), E, RB),
    ("can you tell me where the remote is", where("remote"), H, RB),
    ("what color is the sofa", colour_of(F(name="sofa")), E, RB),
    ("how many trees are there", count_of(F(name="trees")), E, VX),
    ("how many red cubes do you see", count_of(F(name="cubes", colour="red")), M, VX),
    ("what is this", name_of_that(), E, RB),
    ("what's that thing", name_of_that(), M, RB),
    ("what are you doing", DOING, E, RB),
    ("what are you up to right now", DOING, H, RB),
    # existence questions
    ("is there a chair", exists(name="chair"), E, RB),
    ("is there a red ball", exists(name="ball", colour="red"), M, RB),
    ("are there any cows", exists(name="cows"), M, VX),
    ("are there any blue cubes", exists(name="cubes", colour="blue"), M, VX),
    ("do you see a dog", exists(name="dog"), M, RB),
    ("can you see a tree", exists(name="tree"), M, VX),
    ("is there anything green", exists(colour="green"), M, VX),
    ("robot, is there a cup", exists(name="cup"), H, RB),
    # tagging statements
    ("that is a sofa", tag(COREF, "has_tag", "sofa"), E, RB),
    ("this is my desk", tag(COREF, "has_tag", "desk"), M, RB),
    ("that's red", tag(COREF, "has_colour", "red"), E, VX),
    ("this one is big", tag(COREF, "has_size", "big"), M, VX),
    ("the box is heavy", tag(F(name="box"), "has_tag", "heavy"), M, RB),
    ("label this as fragile", tag(COREF, "has_tag", "fragile"), M, RB),
    ("that is a house", tag(COREF, "has_tag", "house"), E, VX),
    ("the cube is green", tag(F(name="cube"), "has_colour", "green"), M, VX),
    # feedback
    ("nice work", reward(True), E, RB),
    ("well done", reward(True), E, VX),
    ("that was bad", reward(False), M, RB),
    # capabilities
    ("what are you capable of", CAN_ANY, M, RB),
    ("what can you help me with", CAN_ANY, H, RB),
    ("tell me what you can do", CAN_ANY, M, RB),
    ("what kind of things can you do", CAN_ANY, M, RB),
    ("what do you know how to do", CAN_ANY, H, RB),
    # stop / resume / undo
    ("stop that", cmd(ctl("STOP")), E, RB),
    ("hold on", cmd(ctl("STOP")), M, RB),
    ("halt", cmd(ctl("STOP")), E, RB),
    ("freeze", cmd(ctl("STOP")), M, RB),
    ("stop walking", cmd(ctl("STOP", "walking")), E, RB),
    ("please stop, that's enough", cmd(ctl("STOP")), H, RB),
    ("keep going", cmd(ctl("RESUME")), M, RB),
    ("continue", cmd(ctl("RESUME")), E, RB),
    ("go back to what you were doing", cmd(ctl("RESUME")), H, RB),
    ("keep digging", cmd(ctl("RESUME", "digging")), M, VX),
    ("undo", cmd(ctl("UNDO")), E, VX),
    ("revert that", cmd(ctl("UNDO")), M, VX),
    ("undo your last action", cmd(ctl("UNDO")), M, VX),
    ("oops, undo that", cmd(ctl("UNDO")), H, VX),
    # chit-chat that stays NOOP
    ("hello there", NOOP, E, RB),
    ("how are you today", NOOP, E, RB),
    ("i built a shed last summer", NOOP, H, VX),
    ("my sister went to the store", NOOP, H, RB),
    ("the weather is nice", NOOP, M, RB),
    ("do you like music", NOOP, M, RB),
    ("what time is it", NOOP, M, RB),
    ("see you later", NOOP, E, RB),
]
